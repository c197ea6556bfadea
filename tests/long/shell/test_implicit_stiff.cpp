// Implicit generalised-alpha at the coupled outer step against the explicit solution, stiffest
// modulus of the paper's range (50 GPa): the explicit reference needs ~1e5 sub-steps, hence the
// long label. Case, reference and tolerance: tests/verification/shell/implicit_case.hpp.
#include "../../verification/shell/implicit_case.hpp"

using implicit_case::compare;

// The coupled run's scheme is "auto" (numerics.shell_integrator default): at 50 GPa it picks
// generalized_alpha and sub-steps the outer step to omega_1 dt <= 1 (IntegratorConfig::
// auto_max_omega1_dt), the regime the 2 % tolerance is derived for. One plain generalised-alpha
// step per outer step (omega_1 dt = 1.34 under the pressure) gave +2.36 % (docs/shell.md).
TEST(ImplicitAtCoupledStep, PressureRampStiff50GPa) { compare(50e9, "pressure", 0.8, "auto"); }
TEST(ImplicitAtCoupledStep, PointLoadStiff50GPa) { compare(50e9, "point", 0.8, "auto"); }
