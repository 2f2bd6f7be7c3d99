#include "constraint_guards.hpp"
namespace g = onestack::plugins::guards;
ONESTACK_PLUGIN("constraint_guards",
                ONESTACK_STAGE(g::InputGuard, "input_guard",
                               "brakes on missing, stale or broken inputs and on an erroneous trajectory"),
                ONESTACK_STAGE(g::AreaGuard, "area_guard", "brakes when the footprint would leave the driving area"),
                ONESTACK_STAGE(g::LimitsGuard, "limits_guard",
                               "brakes when the trajectory asks for more curvature, curvature rate or lateral "
                               "acceleration than the vehicle has"))
