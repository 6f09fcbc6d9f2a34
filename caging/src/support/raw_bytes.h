#pragma once
// Raw copies of counts and arrays between a forked child and its parent
// (run_in_child.h): the same binary on both sides, so no encoding is needed.
#include <cstring>
#include <stdexcept>
#include <string>

namespace caging::internal {

template <class T>
void put_raw(std::string& out, const T* data, std::size_t count) {
  out.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

/// Throws std::runtime_error("WHAT: truncated reply") when `in` ends early.
template <class T>
void take_raw(const std::string& in, std::size_t& at, T* data, std::size_t count, const char* what) {
  if (at + count * sizeof(T) > in.size()) throw std::runtime_error(std::string(what) + ": truncated reply");
  std::memcpy(static_cast<void*>(data), in.data() + at, count * sizeof(T));
  at += count * sizeof(T);
}

}  // namespace caging::internal
