#include "upload.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "http.hpp"

namespace adit::client {
namespace {

std::string read_file(const std::filesystem::path& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw UsageError(std::string(what) + " " + path.string() + ": no such file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(std::string(what) + " " + path.string() + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string url_encode(const std::string& s) {
  std::string out;
  for (const unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == ',') {
      out.push_back(static_cast<char>(c));
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      out += buf;
    }
  }
  return out;
}

void check_prior(const std::string& prior) {
  int fields = 1;
  for (const char c : prior) fields += c == ',';
  if (fields != 4) throw UsageError("--prior '" + prior + "': expected E,N,H,R");
  std::istringstream in(prior);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError("--prior '" + prior + "': '" + item + "' is not a number");
    }
  }
}

std::string mib(std::size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

}  // namespace

Upload build_upload(const LocalizeArgs& a) {
  if (!a.prior.empty()) check_prior(a.prior);
  const std::string scan = read_file(a.scan, "scan");
  if (scan.empty()) throw UsageError("scan " + a.scan.string() + ": the file is empty");
  Upload up;
  up.path = "/v1/maps/" + url_encode(a.map) + "/localize";
  std::string query;
  const auto add = [&](const std::string& k, const std::string& v) {
    query += (query.empty() ? "?" : "&") + k + "=" + url_encode(v);
  };
  if (!a.trajectory) {
    if (a.gravity_aligned) add("gravity_aligned", "true");
    if (!a.prior.empty()) add("prior", a.prior);
    if (!a.format.empty()) add("format", a.format);
    if (a.max_hypotheses > 0) add("max_hypotheses", std::to_string(a.max_hypotheses));
    if (a.timeout_ms > 0) add("timeout_ms", std::to_string(a.timeout_ms));
    up.path += query;
    up.content_type = "application/octet-stream";
    up.body = scan;
    return up;
  }
  const std::string trajectory = read_file(*a.trajectory, "trajectory");
  std::ostringstream options;
  options << "{\"gravity_aligned\": " << (a.gravity_aligned ? "true" : "false");
  if (!a.prior.empty()) options << ", \"prior\": \"" << a.prior << "\"";
  if (!a.format.empty()) options << ", \"format\": \"" << a.format << "\"";
  if (a.max_hypotheses > 0) options << ", \"max_hypotheses\": " << a.max_hypotheses;
  if (a.timeout_ms > 0) options << ", \"timeout_ms\": " << a.timeout_ms;
  options << "}";
  // A boundary that occurs in none of the parts.
  std::string boundary;
  for (unsigned i = 0;; ++i) {
    boundary = "adit-boundary-" + std::to_string(i) + "-7f3a9c";
    const std::string delimiter = "--" + boundary;
    if (scan.find(delimiter) == std::string::npos &&
        trajectory.find(delimiter) == std::string::npos) {
      break;
    }
  }
  const std::string name = a.scan.filename().string();
  std::string& b = up.body;
  b.reserve(scan.size() + trajectory.size() + 1024);
  b += "--" + boundary + "\r\nContent-Disposition: form-data; name=\"scan\"; filename=\"" +
       url_encode(name) + "\"\r\nContent-Type: application/octet-stream\r\n\r\n";
  b += scan;
  b += "\r\n--" + boundary +
       "\r\nContent-Disposition: form-data; name=\"trajectory\"; filename=\"trajectory.tum\"\r\n"
       "Content-Type: text/plain\r\n\r\n";
  b += trajectory;
  b += "\r\n--" + boundary +
       "\r\nContent-Disposition: form-data; name=\"options\"\r\nContent-Type: application/json"
       "\r\n\r\n" +
       options.str() + "\r\n--" + boundary + "--\r\n";
  up.content_type = "multipart/form-data; boundary=" + boundary;
  return up;
}

void ProgressDisplay::update(std::size_t sent, std::size_t total) {
  if (finished_) return;
  const double f = total == 0 ? 1.0 : static_cast<double>(sent) / static_cast<double>(total);
  if (terminal_) {
    const int width = 30;
    const int filled = static_cast<int>(f * width);
    std::cerr << "\r" << what_ << " [" << std::string(static_cast<std::size_t>(filled), '#')
              << std::string(static_cast<std::size_t>(width - filled), '.') << "] "
              << static_cast<int>(f * 100) << "% " << mib(sent) << " / " << mib(total)
              << std::flush;
    return;
  }
  const int step = static_cast<int>(f * 4);  // a line at 0, 25, 50, 75, 100 %
  if (step != last_step_) {
    last_step_ = step;
    std::cerr << what_ << ": sent " << mib(sent) << " of " << mib(total) << " ("
              << static_cast<int>(f * 100) << "%)\n";
  }
}

void ProgressDisplay::done() {
  if (finished_) return;
  finished_ = true;
  if (terminal_) std::cerr << "\n";
  std::cerr << what_ << ": waiting for the server\n";
}

}  // namespace adit::client
