#pragma once
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace caging {

/// A finger placement: a w x n matrix whose column i is finger i (0-based) in
/// R^w (w = 2 or 3). Everywhere a placement is flattened into one vector it is
/// stacked column by column: z = (x_0, x_1, ..., x_{n-1}), z[i*w + k] = X(k, i).

/// One weighted distance term w * |x_i - x_j| of a dispersion (i != j, 0-based).
struct DistanceTerm {
  int i = 0;
  int j = 0;
  double weight = 1.0;
};

/// How a pair dispersion combines its terms.
enum class DispersionForm {
  kSumOfSquares,  ///< sum_e w_e |x_i - x_j|^2 (a quadratic form; adj2, lattice p = 2)
  kSumOfNorms,    ///< sum_e w_e |x_i - x_j|   (ring1, lattice p = 1)
  kMaxOfNorms,    ///< max_e w_e |x_i - x_j|   (distance, maxpair, adjmax, lattice p = inf)
};

/// A dispersion function (thesis 1.3 and 4.2): convex, invariant under rigid
/// motions of the whole formation, least (zero) when all fingers coincide.
/// Every dispersion here is a combination of weighted pairwise distances, which
/// is what the convex solver needs to know (terms() and form()); value() and
/// gradient() are the generic evaluations. Immutable and thread-safe.
class Dispersion {
 public:
  virtual ~Dispersion() = default;

  /// The name it is selected by ("adj2", "maxpair", ...).
  [[nodiscard]] virtual std::string name() const = 0;
  /// Number of fingers n (>= 2).
  [[nodiscard]] virtual int fingers() const = 0;
  [[nodiscard]] virtual DispersionForm form() const = 0;
  /// The distance terms; a pair may appear twice (adj2 with n = 2 is 2 |x_0 - x_1|^2).
  [[nodiscard]] virtual const std::vector<DistanceTerm>& terms() const = 0;
  /// Finger permutations p leaving the value unchanged: value(X) == value(Y) with
  /// Y.col(k) = X.col(p[k]). Contains the identity; closed under composition.
  [[nodiscard]] virtual std::vector<std::vector<int>> symmetries() const = 0;

  /// Value at a w x n placement. Throws InputError if the column count is not n
  /// or w is not 2 or 3.
  [[nodiscard]] double value(const Eigen::Ref<const Eigen::MatrixXd>& placement) const;
  /// A (sub)gradient, w x n: the gradient where the function is smooth; where it
  /// is not (coincident fingers for norm terms, ties for max), one subgradient.
  [[nodiscard]] Eigen::MatrixXd gradient(const Eigen::Ref<const Eigen::MatrixXd>& placement) const;

  /// True for kSumOfSquares: then value(X) = trace(X L X^T) = z^T (L kron I_w) z.
  [[nodiscard]] bool is_quadratic() const { return form() == DispersionForm::kSumOfSquares; }
  /// The weighted graph Laplacian L (n x n) of the terms: L_ii += w, L_jj += w,
  /// L_ij -= w, L_ji -= w per term. For a quadratic dispersion value = trace(X L X^T).
  [[nodiscard]] Eigen::MatrixXd laplacian() const;
  /// Hessian (n w x n w) of a quadratic dispersion in the stacked coordinates:
  /// 2 L kron I_w. Throws std::logic_error if the dispersion is not quadratic.
  [[nodiscard]] Eigen::MatrixXd hessian(int dimension) const;
  /// Homogeneity degree k: value(s X) = s^k value(X) for s > 0, so critical
  /// values scale by s^k when the object is scaled by s. 2 for kSumOfSquares, else 1.
  [[nodiscard]] int scaling_degree() const { return is_quadratic() ? 2 : 1; }

 protected:
  Dispersion() = default;
};

/// A dispersion defined by its terms and form. Adding a new pair dispersion is
/// a subclass (or a direct construction) of this; symmetries are the
/// permutations that map the weighted term multiset onto itself (computed by
/// brute force, at most 8 fingers).
class PairDispersion : public Dispersion {
 public:
  /// Throws InputError on n < 2, a term index out of range, i == j, a weight that
  /// is negative or not finite, or no term with positive weight.
  PairDispersion(std::string name, int fingers, DispersionForm form, std::vector<DistanceTerm> terms);

  [[nodiscard]] std::string name() const override { return name_; }
  [[nodiscard]] int fingers() const override { return fingers_; }
  [[nodiscard]] DispersionForm form() const override { return form_; }
  [[nodiscard]] const std::vector<DistanceTerm>& terms() const override { return terms_; }
  [[nodiscard]] std::vector<std::vector<int>> symmetries() const override;

 private:
  std::string name_;
  int fingers_ = 0;
  DispersionForm form_ = DispersionForm::kSumOfSquares;
  std::vector<DistanceTerm> terms_;
};

/// Parameters of make_dispersion (only `lattice` takes any).
struct DispersionParams {
  /// Lattice edges (i, j, weight), 0-based finger indices, weight >= 0 (zero-weight
  /// edges are dropped; at least one must be positive).
  std::vector<DistanceTerm> edges;
  /// Lattice exponent: 1, 2 or +infinity (std::numeric_limits<double>::infinity()).
  double p = 2.0;
};

/// The dispersion named `name` for n fingers:
///  - "distance": |x_0 - x_1| (n = 2 only);
///  - "maxpair":  max_{i<j} |x_i - x_j|;
///  - "adjmax":   max_i |x_i - x_{i+1 mod n}|;
///  - "adj2":     sum_i |x_i - x_{i+1 mod n}|^2 (the thesis default; for n = 2 the
///                ring has two edges, so this is 2 |x_0 - x_1|^2);
///  - "ring1":    sum_i |x_i - x_{i+1 mod n}| (for n = 2, 2 |x_0 - x_1|);
///  - "lattice":  sum_e w_e |x_i - x_j|^p (p = 1, 2) or max_e w_e |x_i - x_j| (p = inf),
///                over params.edges.
/// Throws InputError naming the problem for an unknown name, n < 2, n != 2 for
/// "distance", edges given to a non-lattice dispersion, a bad p or bad edges.
[[nodiscard]] std::unique_ptr<Dispersion> make_dispersion(const std::string& name, int fingers,
                                                          const DispersionParams& params = {});

/// Names accepted by make_dispersion, in a fixed order.
[[nodiscard]] const std::vector<std::string>& dispersion_names();

}  // namespace caging
