#include "robicp/view/page.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace robicp::view {

extern const char* const kPageTemplate;  // page_template.html, embedded by CMake

std::string default_three_dir() {
  if (const char* env = std::getenv("ROBICP_THREE_DIR")) return env;
#ifdef ROBICP_THREE_DIR
  return ROBICP_THREE_DIR;
#else
  return "";
#endif
}

namespace {
std::string base64(const void* data, size_t size) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (size_t i = 0; i < size; i += 3) {
    const unsigned v = b[i] << 16 | (i + 1 < size ? b[i + 1] << 8 : 0) | (i + 2 < size ? b[i + 2] : 0);
    out += digits[v >> 18 & 63], out += digits[v >> 12 & 63];
    out += i + 1 < size ? digits[v >> 6 & 63] : '=';
    out += i + 2 < size ? digits[v & 63] : '=';
  }
  return out;
}

std::string points_b64(const Eigen::Matrix3Xf& p) { return '"' + base64(p.data(), sizeof(float) * p.size()) + '"'; }

// A weight as a byte: 0..250 for [0, 1], 255 for a point without a pair.
std::string weights_b64(const Eigen::ArrayXf& w, Eigen::Index stride) {
  std::vector<unsigned char> bytes;
  for (Eigen::Index i = 0; i < w.size(); i += stride)
    bytes.push_back(w[i] < 0 ? 255 : static_cast<unsigned char>(std::lround(std::min(w[i], 1.0f) * 250)));
  return '"' + base64(bytes.data(), bytes.size()) + '"';
}

std::string matrix_json(const Eigen::Matrix4f& m) {
  std::ostringstream out;
  out.precision(9);
  for (int i = 0; i < 16; ++i) out << (i ? "," : "[") << m.data()[i];  // column-major, as three.js reads it
  return out.str() + "]";
}

std::string times_json(const StageTimes& t) {
  std::ostringstream out;
  out << "{\"filter reading\":" << t.filter_reading << ",\"filter reference\":" << t.filter_reference
      << ",\"kd-tree\":" << t.kdtree << ",\"matching\":" << t.matching << ",\"outliers\":" << t.outliers
      << ",\"minimization\":" << t.minimization << ",\"checking\":" << t.checking << ",\"total\":" << t.total << "}";
  return out.str();
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) out += c == '"' || c == '\\' ? std::string("\\") + c : c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out + "\"";
}
}  // namespace

namespace {
std::string run_json(const TracedRun& run, Eigen::Index budget) {
  const Eigen::Matrix3Xf& reading = run.trace.reading().points;
  const Eigen::Index stride = budget > 0 && reading.cols() > budget ? (reading.cols() + budget - 1) / budget : 1;
  const Result& r = run.result;
  std::ostringstream out;
  out << "{\"name\":" << quoted(run.name) << ",\"status\":" << quoted(to_string(r.status))
      << ",\"message\":" << quoted(r.message) << ",\"iterations\":" << r.iterations
      << ",\"inlier_ratio\":" << r.inlier_ratio << ",\"reading_points\":" << r.reading_points
      << ",\"reference_points\":" << r.reference_points << ",\"times\":" << times_json(r.times)
      << ",\"reading\":" << points_b64(decimate(reading, budget)) << ",\"initial\":" << matrix_json(map_matrix(run.initial, 1))
      << ",\"steps\":[";
  const auto& its = run.trace.iterations();
  for (size_t i = 0; i < its.size(); ++i)
    out << (i ? "," : "") << "{\"T\":" << matrix_json(map_matrix(its[i].transform, its[i].scale))
        << ",\"w\":" << weights_b64(run.trace.point_weights(i), stride) << "}";
  out << "]}";
  return out.str();
}

bool read_file(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return in.good() || in.eof() ? !text.empty() : false;
}

void replace(std::string& text, const std::string& key, const std::string& value) {
  const size_t at = text.find(key);
  if (at != std::string::npos) text.replace(at, key.size(), value);
}
}  // namespace

std::string write_page(const std::string& path, const Eigen::Matrix3Xf& reference, const std::vector<TracedRun>& runs,
                       const PageOptions& options) {
  std::string three, orbit;
  const std::string dir = options.three_dir.empty() ? default_three_dir() : options.three_dir;
  if (dir.empty()) return "three.js is not in this build (configure with npm on the PATH and ROBICP_VIEW_HTML=ON)";
  if (!read_file(dir + "/build/three.module.min.js", three) ||
      !read_file(dir + "/examples/jsm/controls/OrbitControls.js", orbit))
    return "three.js not found in " + dir + " (build the target robicp_three, or set ROBICP_THREE_DIR)";
  const Eigen::Index half = options.point_budget / 2;
  const Eigen::Index per_run = runs.empty() ? half : std::max<Eigen::Index>(1, half / static_cast<Eigen::Index>(runs.size()));
  std::string data = "{\"reference\":" + points_b64(decimate(reference, half)) + ",\"runs\":[";
  for (size_t i = 0; i < runs.size(); ++i) data += (i ? "," : "") + run_json(runs[i], per_run);
  data += "]}";
  std::string page = kPageTemplate;
  replace(page, "ROBICP_THREE_URL", "data:text/javascript;base64," + base64(three.data(), three.size()));
  replace(page, "ROBICP_ORBIT_URL", "data:text/javascript;base64," + base64(orbit.data(), orbit.size()));
  replace(page, "ROBICP_DATA", data);
  std::ofstream out(path, std::ios::binary);
  out << page;
  return out ? "" : "cannot write " + path;
}

}  // namespace robicp::view
