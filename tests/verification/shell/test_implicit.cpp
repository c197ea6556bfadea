// Implicit generalised-alpha at the coupled outer step against the explicit solution, soft and
// paper-net moduli (the case, reference and tolerance are described in implicit_case.hpp).
#include "implicit_case.hpp"

using implicit_case::compare;

TEST(ImplicitAtCoupledStep, PressureRampSoft0p05GPa) { compare(0.05e9, "pressure", 0.8); }
TEST(ImplicitAtCoupledStep, PressureRampPaperNet0p25GPa) { compare(0.25e9, "pressure", 0.8); }
TEST(ImplicitAtCoupledStep, PointLoadSoft0p05GPa) { compare(0.05e9, "point", 0.8); }
TEST(ImplicitAtCoupledStep, PointLoadPaperNet0p25GPa) { compare(0.25e9, "point", 0.8); }
