#pragma once
// The files a tune ends with, in OUT: best.yaml and robust.yaml (config_writer.hpp), fig2.png (the
// valley plots of these rows in the paper's Fig. 2 style, through gnuplot; skipped with a note without
// it) and report.md (sources and their reference, budget used, the ranked table, the picks, the figure).
#include <ostream>
#include <string>
#include <vector>

#include "robicp/study/results_db.hpp"
#include "robicp/tune/tune.hpp"

namespace robicp::tune {

// Returns the files written, relative to options.out. Throws robicp::Error naming a file it cannot write.
std::vector<std::string> write_tune_outputs(const TuneOptions& options, const TuneResult& result,
                                            const std::vector<study::Row>& rows, std::ostream& log);

}  // namespace robicp::tune
