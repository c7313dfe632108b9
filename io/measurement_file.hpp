#pragma once
// Measured time series for identification: a CSV file with a header row, the first column
// the time `t` [s] (increasing), the others named channels in SI units (e.g. ab1l_acc_z
// [m/s^2], the names of docs/channels.md). A railflex timeseries.csv is such a file.
// Empty fields (no value) are not allowed in the selected columns.

#include <filesystem>
#include <string>
#include <vector>

namespace railflex::io {

struct MeasuredSeries {
  std::vector<double> times;
  std::vector<std::vector<double>> columns;  // one per requested channel, same length as times
};

// Reads the requested channels for t_begin <= t <= t_end. Throws InputError naming the file,
// line and column for a missing column, a malformed number or non-increasing times.
MeasuredSeries read_measurement_csv(const std::filesystem::path& path,
                                    const std::vector<std::string>& channels, double t_begin,
                                    double t_end);

}  // namespace railflex::io
