// Implicit generalised-alpha at the coupled outer step against the explicit solution, stiffest
// modulus of the paper's range (50 GPa): the explicit reference needs ~1e5 sub-steps, hence the
// long label. Case, reference and tolerance: tests/verification/shell/implicit_case.hpp.
#include "../../verification/shell/implicit_case.hpp"

using implicit_case::compare;

TEST(ImplicitAtCoupledStep, PressureRampStiff50GPa) { compare(50e9, "pressure", 0.8); }
TEST(ImplicitAtCoupledStep, PointLoadStiff50GPa) { compare(50e9, "point", 0.8); }
