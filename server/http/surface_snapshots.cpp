// SPDX-License-Identifier: MIT
// Reads back the legacy binary VTK structured grid that io::write_vtk_surface writes (the k = 0
// surface: points, the point field `body`, the cell field `Cp`) and cuts out the wing's upper
// surface with the index conventions of grid/README.md, which the file itself implies.
#include "http/surface_snapshots.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace rollsim::server {
namespace {

// write_snapshot names the files with tau to three decimals ("%08.3f").
constexpr double kTauTolerance = 5e-4;

// The parts of a legacy VTK structured grid that the snapshots use.
struct VtkGrid {
  int ni = 0;
  int nj = 0;
  int nk = 0;
  std::vector<double> points;  // x, y, z of each point, i fastest
  std::map<std::string, std::vector<double>> point_data;
  std::map<std::string, std::vector<double>> cell_data;
};

// Legacy VTK binary data is big-endian.
template <class T>
T big_endian(const char* bytes) {
  std::array<char, sizeof(T)> b;
  std::memcpy(b.data(), bytes, sizeof(T));
  if constexpr (std::endian::native == std::endian::little) std::reverse(b.begin(), b.end());
  T value;
  std::memcpy(&value, b.data(), sizeof(T));
  return value;
}

class VtkReader {
 public:
  explicit VtkReader(const std::string& path) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail("cannot open");
    std::ostringstream text;
    text << in.rdbuf();
    bytes_ = text.str();
  }

  VtkGrid read() {
    VtkGrid g;
    if (line().rfind("# vtk DataFile", 0) != 0) fail("not a legacy VTK file");
    line();  // the title
    if (line() != "BINARY") fail("not a binary VTK file");
    if (line() != "DATASET STRUCTURED_GRID") fail("not a structured grid");
    std::istringstream dims(line());
    std::string key;
    dims >> key >> g.ni >> g.nj >> g.nk;
    if (key != "DIMENSIONS" || !dims || g.ni < 1 || g.nj < 1 || g.nk < 1) fail("no DIMENSIONS");
    std::istringstream points(line());
    std::size_t count = 0;
    std::string type;
    points >> key >> count >> type;
    if (key != "POINTS" || count != std::size_t(g.ni) * g.nj * g.nk) fail("bad POINTS");
    g.points = values(3 * count, type);

    std::map<std::string, std::vector<double>>* fields = nullptr;
    for (std::string l = line(); !l.empty(); l = line()) {
      std::istringstream words(l);
      words >> key;
      if (key == "POINT_DATA" || key == "CELL_DATA") {
        words >> count;
        fields = key == "POINT_DATA" ? &g.point_data : &g.cell_data;
      } else if (key == "SCALARS" && fields != nullptr) {
        std::string name;
        int components = 1;
        words >> name >> type >> components;
        if (line().rfind("LOOKUP_TABLE", 0) != 0) fail("SCALARS " + name + " without LOOKUP_TABLE");
        (*fields)[name] = values(count * std::size_t(std::max(components, 1)), type);
      } else {
        fail("unexpected '" + l + "'");
      }
    }
    return g;
  }

 private:
  // The next non-empty text line (binary blocks end in a newline before the next keyword).
  std::string line() {
    while (pos_ < bytes_.size() && bytes_[pos_] == '\n') ++pos_;
    if (pos_ == bytes_.size()) return {};
    const std::size_t end = std::min(bytes_.find('\n', pos_), bytes_.size());
    std::string l = bytes_.substr(pos_, end - pos_);
    pos_ = std::min(end + 1, bytes_.size());
    return l;
  }

  std::vector<double> values(std::size_t n, const std::string& type) {
    const std::size_t size = type == "double" ? 8 : (type == "float" || type == "int") ? 4 : 0;
    if (size == 0) fail("unsupported data type '" + type + "'");
    if (n > (bytes_.size() - pos_) / size) fail("truncated");
    std::vector<double> out(n);
    for (std::size_t m = 0; m < n; ++m, pos_ += size) {
      const char* p = bytes_.data() + pos_;
      out[m] = type == "double"  ? big_endian<double>(p)
               : type == "float" ? double(big_endian<float>(p))
                                 : double(big_endian<std::int32_t>(p));
    }
    return out;
  }

  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error(std::filesystem::path(path_).filename().string() + ": " + problem);
  }

  std::string path_;
  std::string bytes_;
  std::size_t pos_ = 0;
};

const std::vector<double>& field(const std::map<std::string, std::vector<double>>& fields,
                                 const std::string& name,
                                 std::size_t size,
                                 const std::string& file) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != size) {
    throw std::runtime_error(file + ": no field '" + name + "' of " + std::to_string(size) +
                             " values");
  }
  return it->second;
}

// The trailing-edge station: the last one before the first wake-cut node (body = 0), since
// every node up to the trailing edge lies on the wing or the sting.
int trailing_edge_of(const VtkGrid& g, const std::vector<double>& body) {
  for (int i = 0; i < g.ni; ++i) {
    for (int j = 0; j < g.nj; ++j) {
      if (body[std::size_t(i) + std::size_t(g.ni) * j] == 0.0) return i - 1;
    }
  }
  return g.ni - 1;
}

}  // namespace

std::vector<SnapshotFile> list_snapshots(const std::string& run_dir) {
  static const std::regex kName(R"(surface_cp_tau_([0-9]+\.[0-9]+)\.vtk)");
  std::vector<SnapshotFile> out;
  const std::filesystem::path dir = std::filesystem::path(run_dir) / "snapshots";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (entry.is_regular_file(ec) && std::regex_match(name, m, kName)) {
      out.push_back({std::stod(m[1].str()), entry.path().string()});
    }
  }
  std::sort(out.begin(), out.end(), [](const SnapshotFile& a, const SnapshotFile& b) {
    return a.tau < b.tau;
  });
  return out;
}

std::optional<SnapshotFile> find_snapshot(const std::vector<SnapshotFile>& snapshots,
                                          std::optional<double> tau) {
  if (snapshots.empty()) return std::nullopt;
  if (!tau) return snapshots.back();
  for (const SnapshotFile& s : snapshots) {
    if (std::abs(s.tau - *tau) <= kTauTolerance) return s;
  }
  return std::nullopt;
}

nlohmann::json surface_cp_json(const SnapshotFile& snapshot) {
  const std::string file = std::filesystem::path(snapshot.path).filename().string();
  const VtkGrid g = VtkReader(snapshot.path).read();
  if (g.nk != 1 || g.ni < 2 || g.nj < 5 || (g.nj - 1) % 4 != 0) {
    throw std::runtime_error(file + ": not the body surface of a C-O grid (nj = 4 q + 1, nk = 1)");
  }
  const std::vector<double>& body =
      field(g.point_data, "body", std::size_t(g.ni) * std::size_t(g.nj), file);
  const std::vector<double>& cp =
      field(g.cell_data, "Cp", std::size_t(g.ni - 1) * std::size_t(g.nj - 1), file);
  const int q = (g.nj - 1) / 4;
  const int i_te = trailing_edge_of(g, body);
  if (i_te < 1) throw std::runtime_error(file + ": no wing before the wake cut");

  // The upper surface runs from the port leading edge (j = q) over the upper symmetry plane
  // (j = 2 q) to the starboard leading edge (j = 3 q), apex (i = 0) to trailing edge.
  const int stations = i_te + 1;
  const auto point_index = [&](int i, int j) { return (j - q) * stations + i; };
  nlohmann::json points = nlohmann::json::array();
  for (int j = q; j <= 3 * q; ++j) {
    for (int i = 0; i <= i_te; ++i) {
      const std::size_t n = 3 * (std::size_t(i) + std::size_t(g.ni) * j);
      points.push_back({g.points[n], g.points[n + 1]});
    }
  }
  nlohmann::json sides = {
      {"port", {{"quads", nlohmann::json::array()}, {"cp", nlohmann::json::array()}}},
      {"starboard", {{"quads", nlohmann::json::array()}, {"cp", nlohmann::json::array()}}}};
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (int jc = q; jc < 3 * q; ++jc) {
    nlohmann::json& side = sides[jc < 2 * q ? "port" : "starboard"];
    for (int ic = 0; ic < i_te; ++ic) {
      const double value = cp[std::size_t(ic) + std::size_t(g.ni - 1) * jc];
      side["quads"].push_back({point_index(ic, jc),
                               point_index(ic + 1, jc),
                               point_index(ic + 1, jc + 1),
                               point_index(ic, jc + 1)});
      side["cp"].push_back(value);
      lo = std::min(lo, value);
      hi = std::max(hi, value);
    }
  }
  return {{"tau", snapshot.tau},
          {"file", file},
          {"grid", {{"ni", g.ni}, {"nj", g.nj}, {"i_trailing_edge", i_te}, {"quadrant", q}}},
          {"points", points},
          {"port", sides["port"]},
          {"starboard", sides["starboard"]},
          {"cp_range", {lo, hi}}};
}

}  // namespace rollsim::server
