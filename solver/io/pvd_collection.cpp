// SPDX-License-Identifier: MIT
#include "io/pvd_collection.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "io/atomic_file.hpp"

namespace rollsim::io {
namespace {

constexpr const char* kHeader =
    "<?xml version=\"1.0\"?>\n"
    "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    "  <Collection>\n";
constexpr const char* kFooter = "  </Collection>\n</VTKFile>\n";

// The shortest text that reads back as the same double.
std::string exact_text(double value) {
  char text[32];
  const std::to_chars_result r = std::to_chars(text, text + sizeof text, value);
  return std::string(text, r.ptr);
}

}  // namespace

std::vector<PvdEntry> read_pvd(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is) {
    if (!std::filesystem::exists(path)) return {};
    throw std::runtime_error(path + ": cannot read");
  }
  const std::string text{std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
  const std::size_t header = std::char_traits<char>::length(kHeader);
  const std::size_t footer = std::char_traits<char>::length(kFooter);
  if (!text.starts_with(kHeader) || text.size() < header + footer || !text.ends_with(kFooter)) {
    throw std::runtime_error(path + ": not a ParaView collection written by rollsim");
  }
  static const std::regex data_set(
      R"re(    <DataSet timestep="([^"]*)" group="" part="0" file="([^"]*)"/>)re");
  std::vector<PvdEntry> entries;
  std::istringstream lines(text.substr(header, text.size() - header - footer));
  std::string line;
  std::smatch m;
  while (std::getline(lines, line)) {
    const std::string where = path + ": line " + std::to_string(entries.size() + 4);
    if (!std::regex_match(line, m, data_set)) throw std::runtime_error(where + " is not a DataSet");
    PvdEntry e;
    const std::string t = m[1].str();
    const std::from_chars_result r = std::from_chars(t.data(), t.data() + t.size(), e.timestep);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size()) {
      throw std::runtime_error(where + ": timestep '" + t + "' is not a number");
    }
    e.file = m[2].str();
    entries.push_back(std::move(e));
  }
  return entries;
}

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  std::string text = kHeader;
  for (const PvdEntry& e : entries) {
    if (e.file.empty() || e.file.find_first_of("\"&<>\n") != std::string::npos) {
      throw std::invalid_argument(path + ": data file name '" + e.file + "' is not plain XML text");
    }
    text += "    <DataSet timestep=\"" + exact_text(e.timestep) +
            "\" group=\"\" part=\"0\" file=\"" + e.file + "\"/>\n";
  }
  text += kFooter;
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream os(tmp, std::ios::binary);
    os << text;
    if (!os) throw std::runtime_error(path + ": cannot write");
  });
}

void add_to_pvd(const std::string& path, const PvdEntry& entry) {
  std::vector<PvdEntry> entries = read_pvd(path);
  std::erase_if(entries, [&](const PvdEntry& e) { return e.file == entry.file; });
  entries.push_back(entry);
  std::stable_sort(entries.begin(), entries.end(), [](const PvdEntry& a, const PvdEntry& b) {
    return a.timestep < b.timestep;
  });
  write_pvd(path, entries);
}

}  // namespace rollsim::io
