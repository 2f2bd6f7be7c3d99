#include "trajectory_controller.hpp"
ONESTACK_PLUGIN("trajectory_controller",
                ONESTACK_STAGE(onestack::plugins::TrajectoryController, "trajectory_controller",
                               "trajectory tracker: delay-predicted projection, curvature feed-forward and feedback, steering-rate speed limit"))
