// Convergence study (`barrierdesign study convergence`, SPEC Sec. 1 job 5 and Sec. 6): a ladder
// of runs at finer resolution, the error of each rung against the finest run and against a
// Richardson extrapolation, the observed order, and the cost. study.csv, study.json and the
// error-against-cost plot are written from one ConvergenceStudy (docs/studies.md).
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "io/result.hpp"
#include "render/plot.hpp"

namespace bd::report {

/// Richardson extrapolation from three solutions f1, f2, f3 at steps h1 > h2 > h3 (any ratios),
/// assuming f(h) = f* + C h^p. The order p solves (f1 - f2)/(f2 - f3) = (h1^p - h2^p)/(h2^p - h3^p)
/// (Richardson extrapolation; for unequal ratios as in Celik et al. 2008, J. Fluids Eng.
/// 130:078001, solved here by bisection). `valid` is false when the differences change sign (oscillating
/// or noise-dominated: no asymptotic range) or p falls outside [0.1, 10]; `note` says which.
struct Richardson {
  bool valid = false;
  double order = std::numeric_limits<double>::quiet_NaN();  ///< observed order p (NaN when unknown)
  double estimate = 0;  ///< extrapolated f*
  std::string note;
};
Richardson richardson(double h1, double f1, double h2, double f2, double h3, double f3);

/// One rung of the ladder.
struct StudyRung {
  std::string folder;    ///< result folder of the rung, relative to the study folder
  double h = 1;          ///< step of the ladder relative to rung 0 (1, 1/r, 1/r^2 ...)
  double dx_m = 0;       ///< lattice spacing used (0 without fluid)
  double dt_dem_s = 0;   ///< DEM step used (0 without grains)
  double wall_s = 0;     ///< wall time of the rung (s): the cost
  int exit_code = 0;     ///< SPEC Sec. 4 code of the rung; only 0 and 1 count as results
  std::string status, error;
  io::Scalars values;    ///< recorded quantities (summary scalars and probe finals); with
                         ///< several seeds the mean over the members
  int members = 1;       ///< runs averaged into `values` (one per grain seed)
  io::Scalars sem;       ///< standard error of the mean per quantity (members >= 2 only)
  bool finished() const { return exit_code == 0 || exit_code == 1; }
};

/// Convergence of one quantity over the finished rungs.
struct QuantityConvergence {
  std::string key, unit;
  std::vector<double> value;             ///< per rung (NaN for an unfinished rung)
  std::vector<double> err_finest;        ///< |value - finest| / |finest| (NaN when finest is 0)
  std::vector<double> err_extrapolated;  ///< |value - estimate| / |estimate| (NaN without a valid estimate)
  std::vector<double> sem;               ///< standard error of the rung mean (NaN with one member)
  Richardson richardson;                 ///< from the three finest finished rungs
};

struct ConvergenceStudy {
  std::string scene;   ///< scene file or catalog id studied
  std::string ladder;  ///< dx | dem_dt | all
  double ratio = 2;    ///< refinement ratio between rungs
  std::vector<StudyRung> rungs;
  std::vector<QuantityConvergence> quantities;  ///< filled by analyse_study
};

/// The summary scalars a study records when the result has them (SPEC Sec. 6: F_P, F_S, t_S
/// and the rim energy), in this order; probe finals follow.
const std::vector<std::string>& study_scalar_keys();

/// Fills `s.quantities`: every value present in all finished rungs, errors and Richardson
/// estimates (needs three finished rungs; with fewer only the error against the finest). With
/// seed means (sem known on the three rungs), a difference between neighbouring rungs smaller
/// than twice its standard error sqrt(sem_a^2 + sem_b^2) is not resolved, and no estimate is made.
void analyse_study(ConvergenceStudy& s);

/// Mean and standard error of the mean of the values (n >= 2 for the error; NaN otherwise).
void mean_sem(const std::vector<double>& v, double& mean, double& sem);

/// study.csv: one row per rung: rung, folder, h, dx_m, dt_dem_s, wall_s, exit_code, status, then
/// per quantity `<key>`, `<key>_err_finest`, `<key>_err_extrapolated` (and `<key>_sem` when any
/// rung averages several seeds, after a `members` column), then error.
std::string study_csv(const ConvergenceStudy& s);
/// study.json: the rungs, and per quantity its values, errors and Richardson estimate and order.
std::string study_json(const ConvergenceStudy& s);
/// Relative error against cost (wall time), log-log, one curve per quantity: the error against
/// the Richardson estimate where it is valid, otherwise against the finest rung (which is left out).
render::PlotSpec study_plot_spec(const ConvergenceStudy& s);

}  // namespace bd::report
