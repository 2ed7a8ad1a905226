// SPDX-License-Identifier: MIT
#include "io/history_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>
#include <variant>

#include "io/atomic_file.hpp"

namespace rollsim::io {
namespace {

using flow::StepRecord;

// Every field of a StepRecord in its order, and whether history.csv shows it: one table for the
// CSV and the HDF5 columns, so that neither can drift from the other.
using Member =
    std::variant<int StepRecord::*, double StepRecord::*, std::optional<double> StepRecord::*>;
struct Column {
  const char* name;
  Member member;
  bool in_csv;
};

const Column kColumns[] = {{"step", &StepRecord::step, false},
                           {"tau", &StepRecord::tau, true},
                           {"phi_deg", &StepRecord::phi_deg, true},
                           {"dphi_dtau", &StepRecord::dphi_dtau, true},
                           {"Cl", &StepRecord::Cl, true},
                           {"delta_deg", &StepRecord::delta_deg, true},
                           {"CL", &StepRecord::CL, true},
                           {"CD", &StepRecord::CD, true},
                           {"Cn", &StepRecord::Cn, true},
                           {"inner_cycles", &StepRecord::inner_cycles, true},
                           {"inner_residual", &StepRecord::inner_residual, true},
                           {"inner_drop_orders", &StepRecord::inner_drop_orders, false},
                           {"breakdown_port_x", &StepRecord::breakdown_port_x, true},
                           {"breakdown_starboard_x", &StepRecord::breakdown_starboard_x, true}};

const char* const kGroup = "/history";

// std::to_chars without a precision gives the shortest text that reads back exactly.
template <class T>
void append_field(std::string& out, T value) {
  char text[32];
  const std::to_chars_result end = std::to_chars(text, text + sizeof text, value);
  out.append(text, end.ptr);
}

void append_field(std::string& out, const std::optional<double>& value) {
  if (value) append_field(out, *value);
}

// A field as stored in its HDF5 column, and back.
long to_stored(int value) { return value; }
double to_stored(double value) { return value; }
double to_stored(const std::optional<double>& value) {
  return value.value_or(std::numeric_limits<double>::quiet_NaN());
}

void from_stored(long value, int& field, const std::string& where) {
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    throw std::runtime_error(where + ": " + std::to_string(value) + " is not an int");
  }
  field = static_cast<int>(value);
}
void from_stored(double value, double& field, const std::string&) { field = value; }
void from_stored(double value, std::optional<double>& field, const std::string&) {
  field = std::isnan(value) ? std::nullopt : std::optional<double>(value);
}

}  // namespace

std::string history_csv_header() {
  std::string header;
  for (const Column& column : kColumns) {
    if (!column.in_csv) continue;
    if (!header.empty()) header += ',';
    header += column.name;
  }
  return header;
}

std::string history_csv_row(const StepRecord& record) {
  std::string row;
  bool first = true;
  for (const Column& column : kColumns) {
    if (!column.in_csv) continue;
    if (!first) row += ',';
    first = false;
    std::visit([&](auto member) { append_field(row, record.*member); }, column.member);
  }
  return row;
}

void write_history_csv(const std::string& path, const std::vector<StepRecord>& records) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << history_csv_header() << '\n';
    for (const StepRecord& record : records) out << history_csv_row(record) << '\n';
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write the history");
  });
}

HistoryCsvAppender::HistoryCsvAppender(std::string path) : path_(std::move(path)) {
  out_.open(path_, std::ios::binary | std::ios::app);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path_, ec);
  if (!out_ || ec) throw std::runtime_error(path_ + ": cannot open the history for appending");
  if (size == 0) write_line(history_csv_header());
}

void HistoryCsvAppender::append(const StepRecord& record) { write_line(history_csv_row(record)); }

void HistoryCsvAppender::write_line(const std::string& line) {
  out_ << line << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": cannot append to the history");
}

void write_history_datasets(Hdf5File& f, const std::vector<StepRecord>& records) {
  f.create_group(kGroup);
  for (const Column& column : kColumns) {
    std::visit(
        [&](auto member) {
          using Stored = decltype(to_stored(std::declval<const StepRecord&>().*member));
          std::vector<Stored> values;
          values.reserve(records.size());
          for (const StepRecord& record : records) values.push_back(to_stored(record.*member));
          f.write_dataset(std::string(kGroup) + "/" + column.name, {records.size()}, values.data());
        },
        column.member);
  }
}

std::vector<StepRecord> read_history_datasets(const Hdf5File& f) {
  std::vector<StepRecord> records;
  for (const Column& column : kColumns) {
    const std::string name = std::string(kGroup) + "/" + column.name;
    const std::string where = f.path() + ": " + name;
    std::visit(
        [&](auto member) {
          using Stored = decltype(to_stored(std::declval<const StepRecord&>().*member));
          std::vector<hsize_t> shape;
          std::vector<Stored> values;
          if constexpr (std::is_same_v<Stored, long>) {
            values = f.read_long_dataset(name, shape);
          } else {
            values = f.read_dataset(name, shape);
          }
          if (shape.size() != 1) throw std::runtime_error(where + " is not 1-D");
          if (&column == &kColumns[0]) records.resize(values.size());
          if (values.size() != records.size()) {
            throw std::runtime_error(where + " has " + std::to_string(values.size()) +
                                     " rows, not " + std::to_string(records.size()) + " like " +
                                     kGroup + "/" + kColumns[0].name);
          }
          for (std::size_t n = 0; n < values.size(); ++n) {
            from_stored(values[n], records[n].*member, where);
          }
        },
        column.member);
  }
  return records;
}

void write_history_hdf5(const std::string& path, const std::vector<StepRecord>& records) {
  write_hdf5_atomically(path, kHistoryLayoutVersion, "rollsim run history", [&](Hdf5File& f) {
    write_history_datasets(f, records);
  });
}

std::vector<StepRecord> read_history_hdf5(const std::string& path) {
  const Hdf5File f = Hdf5File::open_read_only(path);
  f.require_layout_version("history", kHistoryLayoutVersion);
  return read_history_datasets(f);
}

}  // namespace rollsim::io
