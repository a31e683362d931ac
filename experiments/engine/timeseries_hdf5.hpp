// A run's time series as HDF5 (scenario key record_format = "hdf5"): DIR/timeseries.h5 holds the
// columns of timeseries.csv (run_outputs.hpp's one column table), one dataset each at the file's
// root, named like the CSV's columns: float64 at full precision (NaN where the CSV leaves a cell
// empty), `step` int64, `stance` fixed-length strings "right"/"left"; each chunked (8192 rows) and
// compressed (shuffle + deflate 4), with the attributes `unit` and `description`. The root's
// attributes: `format` ("biped timeseries 1"), `rows`, `columns` (the names in the CSV's order).
// Built in memory and written in one checked, atomic write (biped/support/atomic_file.hpp). Read by
// biped animate and the reports (readTimeseries), in Python by h5py.
#pragma once

#include "experiments/engine/run_outputs.hpp"

#include <string>
#include <vector>

namespace biped {

// Throws std::runtime_error naming the path and what failed.
// The file's bytes into `out`; `name` names it in messages.
void writeTimeseriesHdf5(const SimulationResult& result, const std::vector<TimeseriesColumn>& columns,
                         std::ostream& out, const std::string& name);

// The samples of a timeseries.h5 as readTimeseriesCsv reads a CSV (the columns the schema reads
// back). Throws std::runtime_error naming the path and the dataset.
Timeseries readTimeseriesHdf5(const std::string& path);

}  // namespace biped
