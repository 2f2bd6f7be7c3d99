#pragma once
#include <nlohmann/json.hpp>

#include "onestack/dds/types.hpp"

namespace onestack::dds::detail {
nlohmann::json to_json_of(const ros::PoseStamped& v);
nlohmann::json to_json_of(const ros::Odometry& v);
nlohmann::json to_json_of(const ros::OccupancyGrid& v);
nlohmann::json to_json_of(const ros::PointCloud2& v);
nlohmann::json to_json_of(const ros::DiagnosticArray& v);
nlohmann::json to_json_of(const ros::Curvepoints& v);
nlohmann::json to_json_of(const ros::ObjectList& v);
nlohmann::json to_json_of(const ros::DrivingArea& v);
nlohmann::json to_json_of(const ros::MissionRequest& v);
nlohmann::json to_json_of(const ros::MissionStatus& v);
nlohmann::json to_json_of(const ros::Route& v);
nlohmann::json to_json_of(const ros::OperatorCommand& v);
nlohmann::json to_json_of(const ros::VehicleState& v);
nlohmann::json to_json_of(const ros::ControlCommand& v);
nlohmann::json to_json_of(const ros::MapInfo& v);
nlohmann::json to_json_of(const ros::TFMessage& v);
nlohmann::json to_json_of(const ros::CommandStatus& v);
}  // namespace onestack::dds::detail
