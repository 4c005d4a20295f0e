#include "adit/slam/frames.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "adit/io/mapped_file.hpp"
#include "adit/io/read.hpp"

namespace adit::slam {
namespace {

namespace fs = std::filesystem;

bool is_frame_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".pcd" || ext == ".ply" || ext == ".las" || ext == ".xyz" || ext == ".bin";
}

bool parse_double(std::string_view s, double& out) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
}

std::vector<double> read_numbers(const fs::path& file, bool last_column) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  std::vector<double> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    std::string_view field = line;
    if (last_column) {
      const auto comma = field.find_last_of(",; ");
      if (comma != std::string_view::npos) field = field.substr(comma + 1);
    }
    double v = 0;
    if (!parse_double(field, v)) {
      if (out.empty() && n == 1) continue;  // header
      throw std::runtime_error(file.string() + " line " + std::to_string(n) + ": '" + line +
                               "' is not a timestamp");
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace

FrameList list_frames(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": not a folder of frames");
  FrameList list;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && is_frame_file(e.path())) list.files.push_back(e.path());
  std::sort(list.files.begin(), list.files.end());
  if (list.files.empty())
    throw std::runtime_error(dir.string() + ": no frames (*.pcd, *.ply, *.las, *.xyz, *.bin)");
  // times.txt may sit in the folder or beside it (the simulator's sections/<id>/times.txt).
  for (const fs::path& cand : {dir / "times.txt", dir.parent_path() / "times.txt"}) {
    if (!fs::is_regular_file(cand)) continue;
    list.times = read_numbers(cand, false);
    list.time_source = cand.string();
    break;
  }
  if (list.times.empty() && fs::is_regular_file(dir / "timestamps.csv")) {
    list.times = read_numbers(dir / "timestamps.csv", true);
    list.time_source = (dir / "timestamps.csv").string();
  }
  if (list.times.empty()) {
    for (const auto& f : list.files) {
      double v = 0;
      if (!parse_double(f.stem().string(), v))
        throw std::runtime_error(dir.string() + ": no times.txt or timestamps.csv, and frame '" +
                                 f.filename().string() + "' is not named by its time");
      list.times.push_back(v > 1e12 ? v * 1e-9 : v);
    }
    list.time_source = "file names";
  }
  if (list.times.size() != list.files.size())
    throw std::runtime_error(list.time_source + ": " + std::to_string(list.times.size()) +
                             " timestamps for " + std::to_string(list.files.size()) + " frames");
  for (std::size_t i = 1; i < list.times.size(); ++i)
    if (!(list.times[i] > list.times[i - 1]))
      throw std::runtime_error(list.time_source + ": timestamp " + std::to_string(i + 1) +
                               " does not increase");
  return list;
}

PointCloud read_frame(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".bin") return io::read_cloud(file).cloud;
  const io::MappedFile map(file);
  const auto bytes = map.bytes();
  if (bytes.size() % 16 != 0)
    throw io::ReadError(file.string() + ": KITTI .bin size " + std::to_string(bytes.size()) +
                        " is not a multiple of 16 bytes (float32 x y z intensity)");
  PointCloud cloud;
  const std::size_t n = bytes.size() / 16;
  cloud.points.reserve(n);
  cloud.intensity.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    float v[4];
    std::memcpy(v, bytes.data() + 16 * i, 16);
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) continue;
    cloud.points.emplace_back(v[0], v[1], v[2]);
    cloud.intensity.push_back(v[3]);
  }
  return cloud;
}

std::vector<ImuSample> read_imu_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the IMU file");
  std::vector<ImuSample> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    double v[7];
    std::size_t k = 0, pos = 0;
    bool ok = true;
    while (k < 7 && ok) {
      const std::size_t end = std::min(line.find(',', pos), line.size());
      ok = parse_double(std::string_view(line).substr(pos, end - pos), v[k]);
      ++k;
      pos = end + 1;
      if (end == line.size() && k < 7) ok = false;
    }
    if (!ok) {
      if (out.empty() && n == 1) continue;  // header
      throw std::runtime_error(file.string() + " line " + std::to_string(n) +
                               ": expected 7 numbers t,gx,gy,gz,ax,ay,az");
    }
    if (!out.empty() && v[0] < out.back().t)
      throw std::runtime_error(file.string() + " line " + std::to_string(n) +
                               ": time goes backwards");
    out.push_back({v[0], {v[1], v[2], v[3]}, {v[4], v[5], v[6]}});
  }
  if (out.size() < 2) throw std::runtime_error(file.string() + ": fewer than 2 IMU samples");
  return out;
}

}  // namespace adit::slam
