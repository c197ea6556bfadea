// The table of a parameter sweep (`barrierdesign sweep`, SPEC Sec. 1 job 4): one row per member
// with its varied values, the key summary scalars of SPEC Sec. 3, the verdict, the exit status
// and the wall time, as sweep.csv and sweep.json (docs/studies.md describes both).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "io/result.hpp"

namespace bd::report {

/// One member of a sweep as the table shows it.
struct SweepRow {
  std::vector<std::pair<std::string, std::string>> values;  ///< varied key -> value text (TOML, as given)
  std::string folder;        ///< member folder name inside the sweep folder
  int exit_code = 0;         ///< the member's exit code (SPEC Sec. 4 codes; -1: not run yet)
  std::string status;        ///< ok | verdict_fail | bad_input | numerical_failure | interrupted | pending
  std::string verdict;       ///< PASS, FAIL or empty
  std::string error;         ///< message of a failed member
  double wall_s = 0;         ///< wall time of the member (s)
  io::Scalars summary;       ///< the member's summary scalars (empty when it failed)
};

/// The summary scalars every sweep row carries (SPEC Sec. 3 keys), in column order.
const std::vector<std::string>& sweep_scalar_keys();

/// sweep.csv: header `member,<vary keys...>,exit_code,status,verdict,<sweep_scalar_keys>,wall_s,error`;
/// a scalar the member does not have is an empty cell; text cells are quoted when needed (RFC 4180).
std::string sweep_csv(const std::vector<std::string>& vary_keys, const std::vector<SweepRow>& rows);

/// sweep.json: {"scene", "vary": [{key, values}], "exit_code", "members": [{folder, values,
/// exit_code, status, verdict, <scalars> (null when absent), wall_s, error}]}.
std::string sweep_json(const std::string& scene, const std::vector<std::pair<std::string, std::vector<std::string>>>& vary,
                       const std::vector<SweepRow>& rows, int exit_code);

/// One CSV cell: quoted (with doubled quotes) when it holds a comma, quote or line break.
std::string csv_cell(const std::string& s);

}  // namespace bd::report
