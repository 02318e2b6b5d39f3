// OSMesa rendering: MuJoCo draws terrain, trunks, robot, sky and the trajectory geoms; the
// canopies are drawn afterwards from the world's mesh with the same camera (fixed-function GL,
// shaded on the CPU), depth-tested against MuJoCo's depth buffer.
#include "sim/render.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "sim/mjcf.h"

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include "common/units.h"

using glio::units::kPi;

namespace sim {
namespace {

struct OsMesaDeleter {
  void operator()(osmesa_context* c) const { OSMesaDestroyContext(c); }
};

// Adds capsule segments of a polyline to the scene (downsampled to >= 0.15 m steps).
void AddPolyline(const worlds::World& world, const RenderPolyline& line, mjvScene* scn) {
  Eigen::Vector3d prev = Eigen::Vector3d::Constant(std::nan(""));
  for (const Eigen::Vector3d& p_in : line.points_world) {
    Eigen::Vector3d p = p_in;
    if (line.on_ground) p.z() = world.terrain.HeightAt(p.x(), p.y()) + 0.05;
    if (std::isnan(prev.x())) {
      prev = p;
      continue;
    }
    if ((p - prev).norm() < 0.15) continue;
    if (scn->ngeom >= scn->maxgeom) return;
    mjvGeom* g = scn->geoms + scn->ngeom;
    const mjtNum size[3] = {0, 0, 0};
    const float rgba[4] = {line.rgba[0], line.rgba[1], line.rgba[2], line.rgba[3]};
    mjv_initGeom(g, mjGEOM_CAPSULE, size, nullptr, nullptr, rgba);
    mjv_makeConnector(g, mjGEOM_CAPSULE, 0.5 * line.width_m, prev.x(), prev.y(), prev.z(), p.x(),
                      p.y(), p.z());
    g->category = mjCAT_DECOR;
    ++scn->ngeom;
    prev = p;
  }
}

// The camera MuJoCo used, as fixed-function projection and modelview matrices.
void LoadMujocoCamera(const mjvScene& scn, int width, int height) {
  const mjvGLCamera cam = mjv_averageCamera(scn.camera, scn.camera + 1);
  const double halfwidth = 0.5 * width / height * (cam.frustum_top - cam.frustum_bottom);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glFrustum(cam.frustum_center - halfwidth, cam.frustum_center + halfwidth, cam.frustum_bottom,
            cam.frustum_top, cam.frustum_near, cam.frustum_far);
  // gluLookAt from position, forward and up.
  const Eigen::Vector3f f =
      Eigen::Vector3f(cam.forward[0], cam.forward[1], cam.forward[2]).normalized();
  const Eigen::Vector3f up(cam.up[0], cam.up[1], cam.up[2]);
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  const float m[16] = {s.x(), u.x(), -f.x(), 0, s.y(), u.y(), -f.y(), 0,
                       s.z(), u.z(), -f.z(), 0, 0,     0,     0,      1};
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glMultMatrixf(m);
  glTranslatef(-cam.pos[0], -cam.pos[1], -cam.pos[2]);
}

// Triangles with two-sided Lambert shading under the same sun as the MJCF, with a little
// darkening towards the ground.
void DrawShadedMesh(const worlds::Mesh& mesh,
                    const Eigen::Vector3f& rgb,
                    float zmin,
                    float height) {
  if (mesh.triangles.empty()) return;
  const Eigen::Vector3f sun = Eigen::Vector3f(0.35f, -0.25f, 1.0f).normalized();
  glDisable(GL_LIGHTING);
  glDisable(GL_TEXTURE_2D);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glBegin(GL_TRIANGLES);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3f& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3f& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
    const float lambert = std::abs(n.dot(sun));
    const float h = std::clamp(((a.z() + b.z() + c.z()) / 3.0f - zmin) / height, 0.0f, 1.0f);
    const float shade = (0.35f + 0.65f * lambert) * (0.75f + 0.25f * h);
    glColor3f(rgb.x() * shade, rgb.y() * shade, rgb.z() * shade);
    glVertex3f(a.x(), a.y(), a.z());
    glVertex3f(b.x(), b.y(), b.z());
    glVertex3f(c.x(), c.y(), c.z());
  }
  glEnd();
}

// The canopies (leaf green) and the structures (weathered wood grey) from the world's meshes.
void DrawCanopies(const worlds::World& world) {
  const float zmin = static_cast<float>(world.terrain.MinHeight());
  const float height =
      static_cast<float>(world.config.trunk_height_m + world.config.canopy_height_m);
  DrawShadedMesh(world.structures, Eigen::Vector3f(0.55f, 0.50f, 0.44f), zmin, height);
  DrawShadedMesh(world.canopies, Eigen::Vector3f(0.20f, 0.52f, 0.16f), zmin, height);
}

void SetCamera(const worlds::World& world,
               const Eigen::Isometry3d& T_world_body,
               const RenderView& view,
               mjvCamera* cam) {
  mjv_defaultCamera(cam);
  cam->type = mjCAMERA_FREE;
  if (view.kind == RenderView::Kind::kChase) {
    const Eigen::Vector3d fwd = T_world_body.linear().col(0);
    const Eigen::Vector3d p = T_world_body.translation();
    cam->lookat[0] = p.x() + 1.5 * fwd.x();
    cam->lookat[1] = p.y() + 1.5 * fwd.y();
    cam->lookat[2] = p.z() - 0.4;
    cam->distance = view.distance_m;
    cam->azimuth = std::atan2(fwd.y(), fwd.x()) * 180.0 / kPi;
    cam->elevation = view.elevation_deg;
  } else {
    const Eigen::Vector2d c = world.bounds.center();
    const Eigen::Vector2d size = world.bounds.sizes();
    cam->lookat[0] = c.x();
    cam->lookat[1] = c.y();
    cam->lookat[2] = world.terrain.HeightAt(c.x(), c.y());
    cam->distance = 0.6 * std::max(size.x(), size.y());
    cam->azimuth = 60.0;
    cam->elevation = -45.0;
  }
}

}  // namespace

bool RenderScenePng(const worlds::World& world,
                    const PhysicsModel& physics,
                    const Eigen::Isometry3d& T_world_body,
                    const std::vector<RenderPolyline>& polylines,
                    const RenderView& view,
                    const std::string& png_path,
                    int width,
                    int height,
                    std::string* error) {
  mjModel* m = physics.model.get();
  width = std::min(width, m->vis.global.offwidth);
  height = std::min(height, m->vis.global.offheight);
  // Off-screen context (llvmpipe): 4x MSAA and shadows cost 2-6x the frame time, so both off.
  std::unique_ptr<osmesa_context, OsMesaDeleter> ctx(
      OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr));
  if (!ctx) {
    *error = "OSMesa: cannot create a context";
    return false;
  }
  std::vector<unsigned char> buffer(static_cast<std::size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(ctx.get(), buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    *error = "OSMesa: cannot make the context current";
    return false;
  }
  // The robot at the requested pose, wheels at rest.
  MjDataPtr d(mj_makeData(m));
  d->qpos[0] = T_world_body.translation().x();
  d->qpos[1] = T_world_body.translation().y();
  d->qpos[2] = T_world_body.translation().z();
  const Eigen::Quaterniond q(T_world_body.linear());
  d->qpos[3] = q.w();
  d->qpos[4] = q.x();
  d->qpos[5] = q.y();
  d->qpos[6] = q.z();
  mj_forward(m, d.get());

  std::size_t segments = 0;
  for (const RenderPolyline& l : polylines) segments += l.points_world.size();
  mjvScene scn;
  mjv_defaultScene(&scn);
  mjv_makeScene(m, &scn, m->ngeom + static_cast<int>(std::min<std::size_t>(segments, 20000)) + 100);
  mjvOption opt;
  mjv_defaultOption(&opt);
  opt.sitegroup[0] = 0;  // hide sensor site markers
  mjvCamera cam;
  SetCamera(world, T_world_body, view, &cam);
  mjvPerturb pert;
  mjv_defaultPerturb(&pert);
  mjrContext con;
  mjr_defaultContext(&con);
  m->vis.quality.offsamples = 0;
  mjr_makeContext(m, &con, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  const mjrRect rect = {0, 0, width, height};
  mjv_updateScene(m, d.get(), &opt, &pert, &cam, mjCAT_ALL, &scn);
  for (const RenderPolyline& l : polylines) AddPolyline(world, l, &scn);
  scn.flags[mjRND_SHADOW] = 0;
  scn.flags[mjRND_REFLECTION] = 0;
  scn.flags[mjRND_SKYBOX] = 1;
  mjr_render(rect, &scn, &con);
  LoadMujocoCamera(scn, width, height);
  DrawCanopies(world);
  if (!view.title.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, rect, view.title.c_str(), nullptr, &con);
  }
  std::vector<unsigned char> rgb(static_cast<std::size_t>(width) * height * 3);
  mjr_readPixels(rgb.data(), nullptr, rect, &con);
  mjr_freeContext(&con);
  mjv_freeScene(&scn);
  // GL rows are bottom-up.
  const std::size_t stride = static_cast<std::size_t>(width) * 3;
  std::vector<unsigned char> flipped(rgb.size());
  for (int r = 0; r < height; ++r) {
    std::copy_n(rgb.data() + static_cast<std::size_t>(height - 1 - r) * stride, stride,
                flipped.data() + static_cast<std::size_t>(r) * stride);
  }
  const int ok =
      stbi_write_png(png_path.c_str(), width, height, 3, flipped.data(), static_cast<int>(stride));
  if (!ok) {
    *error = "cannot write " + png_path;
    return false;
  }
  return true;
}

bool RenderWorldPng(const worlds::World& world,
                    const RobotConfig& robot,
                    const fusion::Extrinsics& extrinsics,
                    const std::string& png_path,
                    int width,
                    int height,
                    std::string* error) {
  PhysicsModel physics = BuildPhysicsModel(world, robot, extrinsics, error);
  if (!physics.model) return false;
  RenderView view;
  view.title = "GLIO-sim orchard: " + std::to_string(world.config.rows) + " rows x " +
               std::to_string(static_cast<int>(world.config.row_length_m)) + " m, seed " +
               std::to_string(world.seed);
  return RenderScenePng(world, physics, InitialBodyPose(world, robot, extrinsics), {}, view,
                        png_path, width, height, error);
}

}  // namespace sim
