#pragma once
// Tables of numbers as CSV (timeseries.csv, profiles.csv), written atomically.
//
// Format: one header line of column names, then one line a row; comma separated, '\n' line
// ends, no trailing comma. Names holding a comma, a quote or a line break are quoted as RFC 4180
// says. Numbers are written in the shortest form that reads back to the same double (std::to_chars,
// independent of the locale), as run.pvd writes its times, so that a frame's time in run.pvd and
// its rows in profiles.csv are the same text; NaN and infinities are written nan, inf and -inf
// (what numpy, pandas and ParaView read back).
#include <filesystem>
#include <string>
#include <vector>

namespace runout::io {

// Throws OutputError when a row's length differs from the number of columns or the file cannot
// be written.
void write_csv_atomically(const std::filesystem::path& target, const std::vector<std::string>& columns,
                          const std::vector<std::vector<double>>& rows);

}  // namespace runout::io
