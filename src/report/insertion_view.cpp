#include "report/insertion_view.hpp"
#include "core/layers.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "mesh/gmsh_import.hpp"
#include "report/figure_inputs.hpp"
#include "report/nice_ticks.hpp"
#include "report/plot_axes.hpp"
#include "report/plot_figure.hpp"
#include "report/plot_text.hpp"
#include "report/run_database.hpp"

namespace needlesteer::report {
namespace {

/// World (m) -> image (px) for one projection, equal scale on both axes, vertical axis up.
struct Projection {
  int h = 0, v = 2;  // world axes shown horizontally and vertically
  double px_per_m = 1.0;
  cv::Point2d world_center, image_center;

  cv::Point2d operator()(const Vec3& p) const {
    return {image_center.x + (p[h] - world_center.x) * px_per_m, image_center.y - (p[v] - world_center.y) * px_per_m};
  }
};

/// A tissue body's rest boundary (a Gmsh mesh or the liver phantom, rebuilt from the study).
struct BodyOutline {
  std::string name;
  std::vector<Vec3> nodes;
  std::vector<Tri> triangles;
  cv::Scalar color;
};

struct Scene {
  std::string title;
  const ScenarioInfo* scenario = nullptr;
  std::vector<BodyOutline> bodies;
  std::vector<StepRow> steps;
  std::vector<ShapeRow> shapes;
  Vec3 final_target = Vec3::Zero();
};

const char kAxisName[] = {'x', 'y', 'z'};

// Light (early) to dark (late) blue: the needle's instants in order.
cv::Scalar instant_color(double f) {
  const cv::Scalar light(233, 200, 150), dark(120, 60, 0);  // BGR
  return light * (1.0 - f) + dark * f;
}

std::vector<cv::Point2d> project(const Projection& P, const std::vector<Vec3>& pts) {
  std::vector<cv::Point2d> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.push_back(P(p));
  return out;
}

void draw_target(cv::Mat& img, const cv::Point2d& c, const cv::Scalar& color) {
  cv::circle(img, cv::Point(static_cast<int>(std::lround(c.x)), static_cast<int>(std::lround(c.y))), 11, color, 3,
             cv::LINE_AA);
  draw_polyline(img, {c + cv::Point2d(-17, 0), c + cv::Point2d(17, 0)}, color, 2);
  draw_polyline(img, {c + cv::Point2d(0, -17), c + cv::Point2d(0, 17)}, color, 2);
}

// Everything but the needle: tissue, trajectory, tip path up to `until` (s), target, scale bar.
Figure draw_background(const Scene& s, const Projection& P, const RenderOptions& o, double until,
                       const std::string& caption) {
  const PlotStyle& st = default_style();
  Figure fig(o.width, o.height, s.title, caption);
  std::vector<LegendEntry> legend;
  cv::Mat& img = fig.canvas();
  for (const BodyOutline& b : s.bodies) {
    // The body's silhouette: its boundary triangles filled into a mask, the mask's outer contours
    // filled translucent and stroked.
    cv::Mat mask = cv::Mat::zeros(img.size(), CV_8U);
    for (const Tri& t : b.triangles) {
      std::vector<cv::Point> tri;
      for (int k : t) {
        const cv::Point2d q = P(b.nodes[static_cast<size_t>(k)]);
        tri.emplace_back(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
      }
      cv::fillConvexPoly(mask, tri, cv::Scalar(255), cv::LINE_8);
    }
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::Mat overlay = img.clone();
    cv::drawContours(overlay, contours, -1, b.color, cv::FILLED, cv::LINE_AA);
    cv::addWeighted(overlay, 0.5, img, 0.5, 0.0, img);
    cv::drawContours(img, contours, -1, b.color * 0.6, 2, cv::LINE_AA);
    legend.push_back({b.name + " at rest", b.color, true});
  }
  if (s.scenario->has_box) {
    const Vec3 lo = s.scenario->box_origin, hi = s.scenario->box_origin + s.scenario->box_size;
    const cv::Point2d pa = P(lo), pb = P(hi);
    const cv::Rect r(cv::Point(static_cast<int>(std::lround(std::min(pa.x, pb.x))),
                               static_cast<int>(std::lround(std::min(pa.y, pb.y)))),
                     cv::Point(static_cast<int>(std::lround(std::max(pa.x, pb.x))),
                               static_cast<int>(std::lround(std::max(pa.y, pb.y)))));
    cv::Mat overlay = img.clone();
    cv::rectangle(overlay, r, cv::Scalar(205, 225, 240), cv::FILLED);
    cv::addWeighted(overlay, 0.6, img, 0.4, 0.0, img);
    cv::rectangle(img, r, cv::Scalar(120, 140, 160), 2, cv::LINE_AA);
    legend.push_back({"tissue at rest", cv::Scalar(205, 225, 240), true});
  }
  std::vector<Vec3> traj, tip;
  for (const auto& r : s.steps) {
    if (std::isfinite(r.target.x())) traj.push_back(r.target);
    if (r.t <= until && std::isfinite(r.tip.x())) tip.push_back(r.tip);
  }
  draw_polyline(img, project(P, traj), st.ink, 2, true);
  draw_polyline(img, project(P, tip), okabe_ito::kBluishGreen, 2);
  draw_target(img, P(s.final_target), okabe_ito::kVermillion);
  // The virtual target at `until`: where the controller was steering the tip then.
  for (auto it = s.steps.rbegin(); it != s.steps.rend(); ++it)
    if (it->t <= until && std::isfinite(it->target.x())) {
      const cv::Point2d c = P(it->target);
      cv::circle(img, cv::Point(static_cast<int>(std::lround(c.x)), static_cast<int>(std::lround(c.y))), 6,
                 okabe_ito::kOrange, cv::FILLED, cv::LINE_AA);
      break;
    }
  legend.push_back({"virtual target path", st.ink, false});
  legend.push_back({"tip path", okabe_ito::kBluishGreen, false});
  legend.push_back({"target", okabe_ito::kVermillion, false});
  legend.push_back({"virtual target", okabe_ito::kOrange, false});
  legend.push_back({"needle (light: early)", instant_color(1.0), false});
  fig.legend(legend);

  // Scale bar: a nice length near 15% of the width, bottom left, and the axis directions.
  const double bar_m = nice_number(0.15 * o.width / P.px_per_m, true);
  const int bar_px = static_cast<int>(std::lround(bar_m * P.px_per_m));
  const cv::Point b0(60, o.height - 60), b1(60 + bar_px, o.height - 60);
  cv::line(img, b0, b1, st.ink, 5, cv::LINE_AA);
  cv::line(img, b0 + cv::Point(0, -10), b0 + cv::Point(0, 10), st.ink, 2, cv::LINE_AA);
  cv::line(img, b1 + cv::Point(0, -10), b1 + cv::Point(0, 10), st.ink, 2, cv::LINE_AA);
  const TextStyle label{st.font, st.label_scale, 1, st.ink};
  draw_text(img, format_tick(bar_m * 1e3, 0) + " mm", {(b0.x + b1.x) / 2, b0.y - 18}, label, HAlign::kCenter);
  const cv::Point o0(o.width - 140, o.height - 50);
  cv::arrowedLine(img, o0, o0 + cv::Point(80, 0), st.ink, 2, cv::LINE_AA, 0, 0.15);
  cv::arrowedLine(img, o0, o0 + cv::Point(0, -80), st.ink, 2, cv::LINE_AA, 0, 0.15);
  draw_text(img, std::string(1, kAxisName[P.h]), o0 + cv::Point(90, 8), label);
  draw_text(img, std::string(1, kAxisName[P.v]), o0 + cv::Point(-8, -90), label, HAlign::kRight);
  return fig;
}

void draw_needle(cv::Mat& img, const Projection& P, const ShapeRow& shape, const cv::Scalar& color, bool label) {
  const auto pts = project(P, shape.nodes);
  draw_polyline(img, pts, color, 4);
  cv::circle(img, cv::Point(static_cast<int>(std::lround(pts.back().x)), static_cast<int>(std::lround(pts.back().y))),
             5, color, cv::FILLED, cv::LINE_AA);
  if (!label) return;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", shape.t);
  const PlotStyle& st = default_style();
  draw_text(img, buf, cv::Point(static_cast<int>(pts.back().x) + 10, static_cast<int>(pts.back().y) - 14),
            {st.font, st.tick_scale, 1, color});
}

}  // namespace

RenderReport render_insertion(const std::filesystem::path& database, const RenderOptions& o) {
  if (o.view != "xy" && o.view != "xz" && o.view != "yz")
    throw InputError("--view", "unknown projection '" + o.view + "' (expected xy, xz or yz)");
  const RunDatabase db(database);
  if (db.empty()) throw InputError(database.string(), "empty database (no study stored)");
  const VariantRow* variant = nullptr;
  for (const auto& v : db.variants())
    if (o.variant.empty() ? variant == nullptr : v.name == o.variant) variant = &v;
  if (!variant) {
    std::string names;
    for (const auto& v : db.variants()) names += (names.empty() ? "" : ", ") + v.name;
    throw InputError("--variant",
                     "no variant '" + o.variant + "' in " + database.string() + " (it has: " + names + ")");
  }
  const TrialRow* trial = nullptr;
  for (const auto& t : variant->trials)
    if (t.trial_index == o.trial) trial = &t;
  if (!trial)
    throw InputError("--trial", "variant '" + variant->name + "' has no trial " + std::to_string(o.trial) + " (" +
                                    std::to_string(variant->trials.size()) + " stored)");
  RenderReport rep;
  Scene s;
  s.scenario = &variant->scenario;
  s.steps = db.steps(trial->id);
  s.shapes = db.shapes(trial->id);
  s.final_target = trial->target;
  if (s.steps.empty() && s.shapes.empty())
    throw InputError(database.string(), "trial " + std::to_string(o.trial) + " of '" + variant->name +
                                            "' has no stored steps or shapes (status " + trial->status + ")");
  if (trial->status != "done")
    rep.messages.push_back("trial status is '" + trial->status + "': drawing what is stored");
  if (s.shapes.empty()) rep.messages.push_back("no needle shapes stored (record.shape_every: 0): needle not drawn");
  if (!s.scenario->has_box) {
    // Rebuild the mesh the study used: the phantom from its settings, a Gmsh file relative to
    // the folder the study file was in (the stored source path), else as written.
    MeshConfig mesh = s.scenario->mesh;
    std::string base_dir;
    if (mesh.source == "gmsh" && std::filesystem::path(mesh.file).is_relative())
      base_dir = std::filesystem::path(db.study_source_path()).parent_path().string();
    std::vector<std::string> volumes{mesh.volume};
    if (!s.scenario->skin_volume.empty()) volumes.push_back(s.scenario->skin_volume);
    try {
      const std::vector<TetMesh> meshes = load_mesh_volumes(mesh, volumes, base_dir);
      const cv::Scalar colors[] = {cv::Scalar(120, 135, 200), cv::Scalar(190, 200, 240)};  // liver, skin (BGR)
      for (std::size_t b = 0; b < meshes.size(); ++b)
        s.bodies.push_back({b == 0 ? (mesh.volume.empty() ? std::string("tissue") : mesh.volume) : volumes[b],
                            meshes[b].nodes, boundary_triangles(meshes[b].tets), colors[std::min<std::size_t>(b, 1)]});
    } catch (const InputError& e) {
      rep.messages.push_back(std::string("tissue outline not drawn: ") + e.what());
    }
  }

  Projection P;
  P.h = o.view[0] - 'x';
  P.v = o.view[1] - 'x';
  // Fit the box, the needle, both paths and the target, with a margin.
  std::vector<Vec3> all{trial->target};
  if (s.scenario->has_box) {
    all.push_back(s.scenario->box_origin);
    all.push_back(s.scenario->box_origin + s.scenario->box_size);
  }
  for (const auto& r : s.steps) {
    if (std::isfinite(r.tip.x())) all.push_back(r.tip);
    if (std::isfinite(r.target.x())) all.push_back(r.target);
  }
  for (const auto& sh : s.shapes) all.insert(all.end(), sh.nodes.begin(), sh.nodes.end());
  for (const auto& b : s.bodies) all.insert(all.end(), b.nodes.begin(), b.nodes.end());
  double h0 = 1e30, h1 = -1e30, v0 = 1e30, v1 = -1e30;
  for (const auto& p : all) {
    if (!std::isfinite(p[P.h]) || !std::isfinite(p[P.v])) continue;
    h0 = std::min(h0, p[P.h]), h1 = std::max(h1, p[P.h]);
    v0 = std::min(v0, p[P.v]), v1 = std::max(v1, p[P.v]);
  }
  const int header = 150, margin = 90;  // title, caption, legend above; scale bar below
  const double span_h = std::max(h1 - h0, 1e-3), span_v = std::max(v1 - v0, 1e-3);
  P.px_per_m = std::min((o.width - 2.0 * margin) / span_h, (o.height - header - 2.0 * margin) / span_v);
  P.world_center = {(h0 + h1) / 2, (v0 + v1) / 2};
  P.image_center = {o.width / 2.0, header + (o.height - header) / 2.0};

  s.title = db.study_name() + ": " + controller_label(variant->controller) + " (variant " + variant->name +
            "), trial " + std::to_string(o.trial) + ", " + std::string(scenario_label(variant->scenario.kind)) +
            ", view " + o.view;

  // The still image: up to `instants` shapes evenly spread over the stored ones, last included.
  const double t_last = s.steps.empty() ? (s.shapes.empty() ? 0.0 : s.shapes.back().t) : s.steps.back().t;
  std::vector<size_t> picks;
  const size_t n = s.shapes.size(), k = std::min<size_t>(n, static_cast<size_t>(std::max(1, o.instants)));
  for (size_t i = 0; i < k; ++i) {
    const size_t idx = k == 1 ? n - 1 : (i * (n - 1)) / (k - 1);
    if (picks.empty() || picks.back() != idx) picks.push_back(idx);
  }
  const std::string caption = "needle at " + std::to_string(picks.size()) +
                              " instants (labels: time); dashed: virtual target sliding along the trajectory; "
                              "circle: the final target at t = 0";
  Figure still = draw_background(s, P, o, t_last, caption);
  for (size_t i = 0; i < picks.size(); ++i) {
    const double f = picks.size() == 1 ? 1.0 : static_cast<double>(i) / static_cast<double>(picks.size() - 1);
    draw_needle(still.canvas(), P, s.shapes[picks[i]], instant_color(f), true);
  }
  std::filesystem::path out = o.out;
  if (out.empty())
    out = db.study_name() + "_" + variant->name + "_trial" + std::to_string(o.trial) + "_" + o.view + ".png";
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  still.save(out);
  rep.written.push_back(out);

  if (!o.frames_dir.empty()) {
    std::filesystem::create_directories(o.frames_dir);
    for (size_t i = 0; i < n; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04zu.png", i);
      char cap[96];
      std::snprintf(cap, sizeof cap, "t = %.2f s (frame %zu of %zu)", s.shapes[i].t, i + 1, n);
      Figure frame = draw_background(s, P, o, s.shapes[i].t, cap);
      draw_needle(frame.canvas(), P, s.shapes[i], instant_color(1.0), false);
      frame.save(o.frames_dir / name);
      rep.written.push_back(o.frames_dir / name);
    }
  }
  return rep;
}

}  // namespace needlesteer::report
