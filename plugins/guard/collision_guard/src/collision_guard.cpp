#include "collision_guard.hpp"
ONESTACK_PLUGIN("collision_guard", ONESTACK_STAGE(onestack::plugins::CollisionGuard, "collision_guard",
                                                   "brakes when the trajectory meets a predicted object"))
