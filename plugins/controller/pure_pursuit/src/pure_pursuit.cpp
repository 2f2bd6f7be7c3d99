#include "pure_pursuit.hpp"
ONESTACK_PLUGIN("pure_pursuit", ONESTACK_STAGE(onestack::plugins::PurePursuit, "pure_pursuit",
                                                "pure-pursuit path tracker with speed look-ahead"))
