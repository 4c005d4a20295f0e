#include "adit/sim/scan.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "adit/sim/random.hpp"

namespace adit::sim {

std::vector<double> frame_times(const SensorSpec& spec, const SimTrajectory& trajectory) {
  std::vector<double> out;
  if (trajectory.empty()) return out;
  const double period = 1.0 / spec.frame_rate_hz;
  const double first =
      std::ceil(trajectory.start() * spec.frame_rate_hz - 1e-9) / spec.frame_rate_hz;
  for (long k = 0;; ++k) {
    const double t = first + k * period;
    if (t + period > trajectory.end() + 1e-9) break;
    out.push_back(t);
  }
  return out;
}

PointCloud simulate_frame(const World& world, const SensorSpec& spec,
                          const SimTrajectory& trajectory, double frame_start_s,
                          const FrameEffects& fx, std::uint64_t seed) {
  if (!world.caster || !world.mesh)
    throw std::invalid_argument("simulate_frame: the world has no mesh");
  const double inf = std::numeric_limits<double>::infinity();
  Random rng(seed);
  PointCloud out;
  const std::vector<SensorRay> rays = frame_rays(spec, frame_start_s);
  out.points.reserve(rays.size());
  for (const SensorRay& ray : rays) {
    const double t = frame_start_s + ray.time_offset_s;
    const Pose pose = trajectory.at(t);
    const Eigen::Vector3d o = pose.position;
    const Eigen::Vector3d d = pose.orientation * ray.direction.cast<double>();
    const RayHit hit = world.caster->cast(o.cast<float>(), d.cast<float>(), 0.0f,
                                          static_cast<float>(spec.max_range_m * 1.05 + 0.5));
    double range = hit.hit ? hit.distance : inf;
    PointLabel label = hit.hit ? world.mesh->labels[hit.triangle] : PointLabel::rock;
    double cos_inc = hit.hit ? std::abs(hit.normal.cast<double>().dot(d)) : 1.0;
    if (fx.movers)
      for (const MovingObject& m : world.movers) {
        const double r = m.intersect(o, d, t);
        if (r < range) {
          range = r;
          label = PointLabel::moving;
          cos_inc = 1.0;
        }
      }
    if (fx.dust)
      for (const DustCloud& c : world.dust) {
        double a, b;
        if (!ray_sphere(o, d, c.centre, c.radius_m, a, b)) continue;
        a = std::max(a, spec.min_range_m);
        b = std::min({b, range, spec.max_range_m});
        if (b <= a) continue;
        const double p = 1.0 - std::exp(-c.returns_per_m * (b - a));
        const double u = rng.uniform();
        if (u < p) {
          // Exponential first-return depth inside the cloud, truncated at b.
          range = a - std::log(1.0 - u) / c.returns_per_m;
          range = std::min(range, b);
          label = PointLabel::dust;
          cos_inc = 1.0;
        }
      }
    const double noise = rng.normal();
    const double drop = rng.uniform();
    if (!(range >= spec.min_range_m && range <= spec.max_range_m)) continue;
    if (fx.noise && drop < spec.dropout_probability) continue;
    if (cos_inc < spec.grazing_cos) continue;
    const double r = fx.noise ? range + spec.range_sigma_m * noise : range;
    out.points.push_back((ray.direction.cast<double>() * r).cast<float>());
    out.time.push_back(t);
    out.ring.push_back(ray.ring);
    float intensity = 0;
    switch (label) {
      case PointLabel::infrastructure:
        intensity = float(60 + 120 * cos_inc);
        break;
      case PointLabel::dust:
        intensity = float(4 + 8 * rng.uniform());
        break;
      case PointLabel::moving:
        intensity = 90.0f;
        break;
      default:
        intensity = float((20 + 60 * cos_inc) / (1.0 + 0.002 * r * r));
        break;
    }
    out.intensity.push_back(intensity);
    out.classification.push_back(static_cast<std::uint8_t>(label));
  }
  return out;
}

}  // namespace adit::sim
