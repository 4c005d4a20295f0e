#include "adit/sim/presets.hpp"

#include <cmath>
#include <stdexcept>

#include "adit/sim/random.hpp"

namespace adit::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Drift root(const std::string& name, const Eigen::Vector3d& start, double heading_rad) {
  Drift d;
  d.name = name;
  d.centerline = {start, start + Eigen::Vector3d(std::cos(heading_rad), std::sin(heading_rad), 0)};
  return d;
}

int add(MineLayout& m, Drift d) {
  m.drifts.push_back(std::move(d));
  return static_cast<int>(m.drifts.size()) - 1;
}

void zone(MineLayout& m, int drift, double from, double to, SectionType type) {
  m.zones.push_back({drift, from, to, type});
}

Infrastructure services() {
  Infrastructure in;
  in.pipes = in.cables = in.vent_duct = in.rock_bolts = true;
  return in;
}

// A niche (short dead end) or a refuge bay with a parked loader.
int niche(MineLayout& m, int parent, double at, double side, bool bay) {
  Drift d = make_branch(m, parent, at, side * 90 * kDeg,
                        (bay ? 12.0 : 3.5) + 0.5 * m.drifts[parent].profile.width_m,
                        m.drifts[parent].name + (bay ? "_bay" : "_niche"));
  d.type = SectionType::niche;
  d.profile.width_m = bay ? 7.0 : 2.6;
  d.profile.height_m = bay ? 5.0 : 3.2;
  d.profile.wall_height_m = bay ? 3.5 : 2.2;
  d.infra.equipment = bay;
  return add(m, d);
}

void add_negatives(MineLayout& m, const Eigen::Vector3d& at) {
  // Not in the map: isolated drifts far from the mapped network.
  Drift a = root("negative_curve", at, 0.3);
  append_straight(a.centerline, 22);
  append_arc(a.centerline, 20, 55 * kDeg);
  append_straight(a.centerline, 25);
  a.in_map = false;
  a.infra = services();
  const int ia = add(m, a);
  Drift b = make_branch(m, ia, 15, -90 * kDeg, 24, "negative_curve_branch");
  b.in_map = false;
  add(m, b);
  Drift c = root("negative_straight", at + Eigen::Vector3d(0, 120, 0), -0.2);
  append_straight(c.centerline, 70, 0.01);
  c.in_map = false;
  c.infra.pipes = c.infra.rails = true;
  const int ic = add(m, c);
  niche(m, ic, 35, 1, false);
  m.drifts.back().in_map = false;
}

MineLayout demo(std::uint64_t seed) {
  Random rng(stream_seed(seed, "layout"));
  MineLayout m;
  m.preset = "demo";
  // The main drift: level 1, a curve, a ramp at 7 deg down 20 m, level 2.
  Drift main = root("main", {0, 0, 0}, 0.0);
  append_straight(main.centerline, 69);
  append_arc(main.centerline, 25, 60 * kDeg);
  append_straight(main.centerline, 80);
  append_arc(main.centerline, 30, -45 * kDeg);
  append_straight(main.centerline, 60);
  const double grade = -std::tan(7.0 * kDeg);
  const double ramp_from = path_length(main.centerline);
  append_arc(main.centerline, 40, 90 * kDeg, grade);
  const double drop_arc = 40 * 0.5 * M_PI * -grade;
  append_straight(main.centerline, (20.0 - drop_arc) / -grade, grade);
  const double ramp_to = path_length(main.centerline);
  append_straight(main.centerline, 80);
  append_arc(main.centerline, 25, 70 * kDeg);
  append_straight(main.centerline, 70 + rng.uniform(0, 5));
  main.infra = services();
  main.profile.rut_depth_m = 0.06;
  const int im = add(m, main);
  zone(m, im, 5, 65, SectionType::regular_drift);
  zone(m, im, 69, 95, SectionType::curved_drift);
  zone(m, im, ramp_from + 5, ramp_to - 5, SectionType::ramp);
  zone(m, im, ramp_to + 80, ramp_to + 110, SectionType::curved_drift);

  // An X intersection at 40 m: a cross-cut with a sump and railings, and a heading.
  Drift xa = make_branch(m, im, 40, 90 * kDeg, 32, "crosscut_sump");
  xa.type = SectionType::railing_sump;
  xa.sump_depth_m = 1.2;
  xa.infra.railings = true;
  const int ixa = add(m, xa);
  zone(m, ixa, 12, 32, SectionType::railing_sump);
  Drift xb = make_branch(m, im, 40, -90 * kDeg, 40, "heading_door");
  xb.infra.door = true;
  xb.infra.cables = true;
  add(m, xb);
  zone(m, im, 30, 50, SectionType::intersection);

  // A T at 190 m to a curved drift with an irregular ceiling.
  Drift t = make_branch(m, im, 190, 80 * kDeg, 30, "irregular_drift");
  append_arc(t.centerline, 22, -60 * kDeg);
  append_straight(t.centerline, 45);
  t.type = SectionType::irregular_ceiling;
  t.roof_relief_scale = 2.5;
  t.overbreak_per_100m = 18;
  const int it = add(m, t);
  zone(m, it, 10, 95, SectionType::irregular_ceiling);
  zone(m, im, 180, 200, SectionType::intersection);

  niche(m, im, 110, -1, false);
  niche(m, im, 250, 1, true);
  niche(m, it, 60, 1, false);

  // Level 2: a cross-cut with rails and a niche.
  Drift c = make_branch(m, im, ramp_to + 30, -90 * kDeg, 70, "level2_crosscut");
  c.infra.rails = c.infra.pipes = true;
  const int ic = add(m, c);
  zone(m, ic, 10, 65, SectionType::regular_drift);
  zone(m, im, ramp_to + 20, ramp_to + 40, SectionType::intersection);
  niche(m, ic, 40, 1, false);
  Drift h = make_branch(m, im, ramp_to + 60, 90 * kDeg, 45, "level2_heading");
  add(m, h);

  add_negatives(m, {60, 320, -60});
  return m;
}

MineLayout single(const std::string& name, std::uint64_t seed) {
  Random rng(stream_seed(seed, "layout"));
  MineLayout m;
  m.preset = name;
  Drift d = root(name, {0, 0, 0}, 0.0);
  d.infra = services();
  if (name == "regular_drift") {
    append_straight(d.centerline, 119);
    append_arc(d.centerline, 80, 10 * kDeg);
    const int i = add(m, d);
    zone(m, i, 5, 125, SectionType::regular_drift);
    niche(m, i, 60, 1, false);
  } else if (name == "irregular_ceiling") {
    append_straight(d.centerline, 119);
    d.roof_relief_scale = 2.5;
    d.overbreak_per_100m = 18;
    d.type = SectionType::irregular_ceiling;
    const int i = add(m, d);
    zone(m, i, 5, 115, SectionType::irregular_ceiling);
  } else if (name == "curved_drift") {
    append_straight(d.centerline, 19);
    append_arc(d.centerline, 25, 70 * kDeg);
    append_straight(d.centerline, 20);
    append_arc(d.centerline, 30, -80 * kDeg);
    append_straight(d.centerline, 30);
    d.type = SectionType::curved_drift;
    const int i = add(m, d);
    zone(m, i, 5, path_length(m.drifts[i].centerline) - 5, SectionType::curved_drift);
  } else if (name == "intersection") {
    append_straight(d.centerline, 119);
    const int i = add(m, d);
    Drift a = make_branch(m, i, 40, 90 * kDeg, 35, "x_left");
    add(m, a);
    Drift b = make_branch(m, i, 40, -90 * kDeg, 35, "x_right");
    add(m, b);
    Drift c = make_branch(m, i, 85, 60 * kDeg, 40, "t_left");
    add(m, c);
    zone(m, i, 30, 50, SectionType::intersection);
    zone(m, i, 75, 95, SectionType::intersection);
  } else if (name == "railing_sump") {
    append_straight(d.centerline, 79);
    const int i = add(m, d);
    Drift s = make_branch(m, i, 40, 90 * kDeg, 40, "sump");
    s.sump_depth_m = 1.5;
    s.sump_length_m = 10;
    s.infra.railings = true;
    s.type = SectionType::railing_sump;
    const int is = add(m, s);
    zone(m, is, 10, 40, SectionType::railing_sump);
    zone(m, i, 5, 75, SectionType::regular_drift);
  } else if (name == "straight_featureless") {
    append_straight(d.centerline, 249);
    d.infra = {};
    d.relief_scale = 0.3;
    d.overbreak_per_100m = 0;
    d.type = SectionType::straight_featureless;
    const int i = add(m, d);
    zone(m, i, 5, 245, SectionType::straight_featureless);
  } else if (name == "twin_drifts") {
    d.centerline = {{0, -5, 0}};
    append_line(d.centerline, {0, 60, 0});
    d.infra = {};
    const int i = add(m, d);
    const std::uint64_t twin_seed = stream_seed(seed, "twin");
    for (int k = 0; k < 2; ++k) {
      Drift t = make_branch(m, i, 15 + 40 * k, -90 * kDeg, 100, k == 0 ? "twin_a" : "twin_b");
      t.relief_seed = twin_seed;
      t.relief_shift = Eigen::Vector3d(0, 40.0 * k, 0);
      t.infra = services();
      t.type = SectionType::twin_drifts;
      const int it = add(m, t);
      zone(m, it, 10, 95, SectionType::twin_drifts);
    }
  }
  (void)rng;
  return m;
}

MineLayout large(std::uint64_t seed) {
  Random rng(stream_seed(seed, "layout"));
  MineLayout m;
  m.preset = "large";
  const double grade = -std::tan(7.0 * kDeg);
  Drift spine = root("level1_spine", {0, 0, 0}, 0.5 * M_PI);
  append_straight(spine.centerline, 179);
  int spine_id = add(m, spine);
  for (int level = 0; level < 3; ++level) {
    const double y0 = m.drifts[spine_id].centerline.back().y() - 180.0;
    std::vector<int> drifts;
    for (int k = 0; k < 4; ++k) {
      const double at =
          project_onto(m.drifts[spine_id].centerline,
                       {0, y0 + 20 + 50.0 * k, m.drifts[spine_id].centerline.back().z()});
      Drift d = make_branch(m, spine_id, at, -90 * kDeg, 800 + rng.uniform(0, 40),
                            "level" + std::to_string(level + 1) + "_drift" + std::to_string(k));
      d.infra = services();
      drifts.push_back(add(m, d));
      zone(m, drifts.back(), 20, 780, SectionType::regular_drift);
    }
    for (int c = 1; c <= 8; ++c) {
      Drift x = make_branch(m, drifts[0], 100.0 * c - 5 + rng.uniform(0, 10), 90 * kDeg, 150,
                            "level" + std::to_string(level + 1) + "_crosscut" + std::to_string(c));
      x.cap_end = false;
      add(m, x);
      zone(m, drifts[1], 100.0 * c - 15, 100.0 * c + 15, SectionType::intersection);
    }
    if (level == 2) break;
    m.drifts[spine_id].cap_end = false;  // the ramp continues the spine
    Drift ramp = make_branch(m, spine_id, path_length(m.drifts[spine_id].centerline), 0.0, 1.0,
                             "ramp" + std::to_string(level + 1));
    ramp.centerline.pop_back();
    ramp.centerline.push_back(ramp.centerline.back() + Eigen::Vector3d(0, 1, grade));
    append_straight(ramp.centerline, 25.0 / -grade - 1, grade);
    append_straight(ramp.centerline, 180);
    ramp.infra = services();
    spine_id = add(m, ramp);
    zone(m, spine_id, 20, 180, SectionType::ramp);
  }
  add_negatives(m, {1200, 0, -100});
  return m;
}

}  // namespace

const std::vector<PresetInfo>& presets() {
  static const std::vector<PresetInfo> list = {
      {"demo", "~1 km on two levels joined by a 7 deg ramp 20 m high; every section type"},
      {"regular_drift", "a 120 m drift with services and a niche"},
      {"irregular_ceiling", "a 120 m drift with deep overbreak in the roof"},
      {"curved_drift", "an S-curve, radii 25 and 30 m"},
      {"intersection", "an X and a T intersection on a 120 m drift"},
      {"railing_sump", "a cross-cut ending in a sump with handrails"},
      {"straight_featureless", "a 250 m straight smooth drift, no services (degenerate)"},
      {"twin_drifts", "two parallel drifts with identical rock and services (ambiguous)"},
      {"large", "three levels of parallel drifts and cross-cuts, ~15 km"},
  };
  return list;
}

MineLayout make_layout(const std::string& name, std::uint64_t seed) {
  if (name == "demo") return demo(seed);
  if (name == "large") return large(seed);
  for (const auto& p : presets())
    if (p.name == name) {
      MineLayout m = single(name, seed);
      add_negatives(m, {0, 250, -40});
      return m;
    }
  std::string names;
  for (const auto& p : presets()) names += (names.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("unknown preset '" + name + "'; presets: " + names);
}

}  // namespace adit::sim
