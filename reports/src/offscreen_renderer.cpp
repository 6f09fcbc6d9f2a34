// The only file that talks to OSMesa and MuJoCo's renderer. Recipe
// (shared/DEPENDENCIES.md): OSMesa context with RGBA, 24 depth and 8 stencil
// bits, compatibility profile, made current on a buffer of the model's
// offscreen size; then MuJoCo's scene and context, the offscreen buffer,
// mj_forward before the first mjv_updateScene, render, read, flip the rows.
#include "caging/reports/offscreen_renderer.h"

#include <cstring>
#include <mutex>
#include <stdexcept>

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include "caging/validation/mjcf_text.h"

namespace caging::reports {
namespace {

void throwing_mujoco_error(const char* msg) { throw std::runtime_error(std::string("MuJoCo error: ") + msg); }

std::string xml_number(double v) { return validation::mjcf_number(v, 9); }

// MuJoCo exits the process on an error unless a handler is set. The
// validation library installs its own (which also throws); only fill the gap.
void ensure_error_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!mju_user_error) mju_user_error = throwing_mujoco_error;
  });
}

mjModel* load_model(const std::string& mjcf) {
  ensure_error_handler();
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "caging_render.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(mjcf.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the in-memory file");
  std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, name)], mjcf.data(), mjcf.size());
  char error[1024] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(name, &vfs, error, sizeof error);
  } catch (...) {
    mj_deleteVFS(&vfs);
    throw;
  }
  mj_deleteVFS(&vfs);
  if (!m) throw std::runtime_error(std::string("MuJoCo could not load the scene to render: ") + error);
  return m;
}

}  // namespace

std::string prepare_for_rendering(const std::string& mjcf, int width, int height, const RenderStyle& style) {
  const auto open = mjcf.find("<mujoco");
  if (open == std::string::npos) throw std::invalid_argument("prepare_for_rendering: no <mujoco> element");
  if (mjcf.find("<visual") != std::string::npos)
    throw std::invalid_argument("prepare_for_rendering: the model already has a <visual> block");
  const auto end = mjcf.find('>', open);
  if (end == std::string::npos) throw std::invalid_argument("prepare_for_rendering: unterminated <mujoco> tag");
  const std::string bg = xml_number(style.background.x()) + " " + xml_number(style.background.y()) + " " +
                         xml_number(style.background.z());
  std::string add;
  add += "\n  <visual>\n";
  add += "    <global offwidth=\"" + std::to_string(width) + "\" offheight=\"" + std::to_string(height) +
         "\" fovy=\"" + xml_number(style.fovy) + "\"/>\n";
  add += "    <quality shadowsize=\"0\" offsamples=\"" + std::to_string(style.multisamples) + "\"/>\n";
  add += "    <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.55 0.55 0.55\" specular=\"0.1 0.1 0.1\"/>\n";
  add += "    <map znear=\"0.01\" zfar=\"200\"/>\n";
  add += "  </visual>\n";
  add += "  <asset>\n    <texture name=\"caging_sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"" + bg + "\" rgb2=\"" + bg +
         "\" width=\"8\" height=\"8\"/>\n  </asset>\n";
  add += "  <worldbody>\n    <light name=\"caging_key\" directional=\"true\" pos=\"0 0 50\" dir=\"-0.3 -0.4 -1\" "
         "diffuse=\"0.35 0.35 0.35\" specular=\"0 0 0\" castshadow=\"false\"/>\n  </worldbody>";
  std::string out = mjcf;
  out.insert(end + 1, add);
  return out;
}

struct OffscreenRenderer::Impl {
  int width = 0, height = 0;
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> buffer;  // OSMesa's colour buffer (RGBA)
  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjvScene scene;
  mjvOption option;
  mjrContext context;
  bool scene_made = false, context_made = false;

  void make_current() {
    if (!OSMesaMakeCurrent(gl, buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed");
  }
  ~Impl() {
    if (gl && context_made) {
      OSMesaMakeCurrent(gl, buffer.data(), GL_UNSIGNED_BYTE, width, height);
      mjr_freeContext(&context);
    }
    if (scene_made) mjv_freeScene(&scene);
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
    if (gl) OSMesaDestroyContext(gl);
  }
};

OffscreenRenderer::OffscreenRenderer(const std::string& mjcf, int width, int height, const RenderStyle& style)
    : impl_(std::make_unique<Impl>()) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw std::invalid_argument("renderer: picture size must be 16 to 8192 pixels a side, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  auto& I = *impl_;
  I.width = width;
  I.height = height;
  I.m = load_model(prepare_for_rendering(mjcf, width, height, style));
  I.d = mj_makeData(I.m);
  if (!I.d) throw std::runtime_error("MuJoCo: mj_makeData failed");
  const int attribs[] = {OSMESA_FORMAT,       OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_ACCUM_BITS,   0,           OSMESA_PROFILE,    OSMESA_COMPAT_PROFILE, 0};
  I.gl = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!I.gl) throw std::runtime_error("OSMesa: OSMesaCreateContextAttribs failed");
  I.buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
  I.make_current();
  mjv_defaultOption(&I.option);
  mjv_defaultScene(&I.scene);
  mjv_makeScene(I.m, &I.scene, 2000);
  I.scene_made = true;
  mjr_defaultContext(&I.context);
  mjr_makeContext(I.m, &I.context, mjFONTSCALE_150);
  I.context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &I.context);
  if (I.context.currentBuffer != mjFB_OFFSCREEN)
    throw std::runtime_error("MuJoCo: the offscreen buffer is not supported by this OpenGL context");
  mj_forward(I.m, I.d);
}

OffscreenRenderer::~OffscreenRenderer() = default;

int OffscreenRenderer::width() const { return impl_->width; }
int OffscreenRenderer::height() const { return impl_->height; }
int OffscreenRenderer::qpos_size() const { return impl_->m->nq; }
int OffscreenRenderer::mocap_count() const { return impl_->m->nmocap; }

void OffscreenRenderer::set_qpos(const std::vector<double>& qpos) {
  if (static_cast<int>(qpos.size()) != impl_->m->nq)
    throw std::invalid_argument("renderer: qpos has " + std::to_string(qpos.size()) + " values, the model " +
                                std::to_string(impl_->m->nq));
  for (int i = 0; i < impl_->m->nq; ++i) impl_->d->qpos[i] = qpos[static_cast<std::size_t>(i)];
}

void OffscreenRenderer::set_mocap_position(int mocap, const Vec3& position) {
  if (mocap < 0 || mocap >= impl_->m->nmocap) throw std::invalid_argument("renderer: no such mocap body");
  for (int k = 0; k < 3; ++k) impl_->d->mocap_pos[3 * mocap + k] = position[k];
}

Image OffscreenRenderer::render(const Camera& camera, const std::string& label) {
  auto& I = *impl_;
  I.make_current();
  mj_forward(I.m, I.d);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  for (int k = 0; k < 3; ++k) cam.lookat[k] = camera.lookat[k];
  cam.distance = camera.distance;
  cam.azimuth = camera.azimuth;
  cam.elevation = camera.elevation;
  mjv_updateScene(I.m, I.d, &I.option, nullptr, &cam, mjCAT_ALL, &I.scene);
  I.scene.flags[mjRND_SHADOW] = 0;
  I.scene.flags[mjRND_REFLECTION] = 0;
  I.scene.flags[mjRND_SKYBOX] = 1;
  const mjrRect viewport{0, 0, I.width, I.height};
  mjr_render(viewport, &I.scene, &I.context);
  if (!label.empty()) mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label.c_str(), nullptr, &I.context);
  Image bottom_up(I.width, I.height);
  mjr_readPixels(bottom_up.rgb.data(), nullptr, viewport, &I.context);
  Image out(I.width, I.height);
  const std::size_t row = static_cast<std::size_t>(I.width) * 3;
  for (int y = 0; y < I.height; ++y)
    std::memcpy(out.rgb.data() + static_cast<std::size_t>(y) * row,
                bottom_up.rgb.data() + static_cast<std::size_t>(I.height - 1 - y) * row, row);
  return out;
}

}  // namespace caging::reports
