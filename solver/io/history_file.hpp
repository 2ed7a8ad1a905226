// SPDX-License-Identifier: MIT
// The history of a coupled run, one flow::StepRecord per physical step, as CSV (history.csv: the
// form the service serves and people plot) and as HDF5 columns, the layout a checkpoint carries
// too. CSV numbers are the shortest text that reads back as the same double, so a row is a
// function of the numbers alone and identical histories give byte-identical files.
//
//   CSV: tau,phi_deg,dphi_dtau,Cl,delta_deg,CL,CD,Cn,inner_cycles,inner_residual,
//        breakdown_port_x,breakdown_starboard_x (an empty field: no breakdown over the wing)
//   HDF5: /history/<field> one 1-D dataset per StepRecord field, int64 for step and
//        inner_cycles, float64 otherwise (NaN: no breakdown); attributes of /: layout_version,
//        kind
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "flow/simulation_state.hpp"
#include "io/hdf5_file.hpp"

namespace rollsim::io {

inline constexpr long kHistoryLayoutVersion = 1;

// The header line and one row, both without the line end.
std::string history_csv_header();
std::string history_csv_row(const flow::StepRecord& record);

// The header and every row, written atomically (temporary file, fsync, rename).
void write_history_csv(const std::string& path, const std::vector<flow::StepRecord>& records);

// Appends rows to a history.csv as a run goes, each flushed as soon as it is written; a new or
// empty file gets the header first. Throws std::runtime_error naming the file if it cannot be
// opened or written.
class HistoryCsvAppender {
 public:
  explicit HistoryCsvAppender(std::string path);
  void append(const flow::StepRecord& record);

 private:
  void write_line(const std::string& line);

  std::string path_;
  std::ofstream out_;
};

// Written atomically; reading throws std::runtime_error naming the file and the column.
void write_history_hdf5(const std::string& path, const std::vector<flow::StepRecord>& records);
std::vector<flow::StepRecord> read_history_hdf5(const std::string& path);

// The group /history and its columns, shared with the checkpoint; reading checks that every
// column is 1-D and as long as the others.
void write_history_datasets(Hdf5File& file, const std::vector<flow::StepRecord>& records);
std::vector<flow::StepRecord> read_history_datasets(const Hdf5File& file);

}  // namespace rollsim::io
