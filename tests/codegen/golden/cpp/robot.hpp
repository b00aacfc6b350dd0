// generated from striker.fsc by fsc — do not edit
// The abstract robot of platform soccer: what conditions read and actions act on.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "fsc/runtime.hpp"

namespace striker_fsc {

struct Robot {
  bool ballknown = false;  // the ball has been seen recently
  bool fallen = false;  // the robot lies on the ground
  struct ball_type {
    double distance = 10.0;  // distance to the ball (m)
    double angle = 0.0;  // bearing of the ball (rad)
    double lastseen = 1000000.0;  // seconds since the ball was last seen
  } ball;
  struct goal_type {
    double distance = 10.0;  // distance to the opponent goal (m)
    double angle = 0.0;  // bearing of the opponent goal (rad)
  } goal;
  struct pose_type {
    double x = 0.0;  // own position along the field (m)
    double y = 0.0;  // own position across the field (m)
    double theta = 0.0;  // own heading (rad)
  } pose;
};

// Stores one input value (dotted name, SPEC section 7); false: no such field.
inline bool set_field([[maybe_unused]] Robot& robot, [[maybe_unused]] std::string_view name,
                      [[maybe_unused]] const ::fsc::Value& value) {
  if (name == "ballknown") {
    robot.ballknown = value.as_bool();
    return true;
  }
  if (name == "fallen") {
    robot.fallen = value.as_bool();
    return true;
  }
  if (name == "ball.distance") {
    robot.ball.distance = value.as_double();
    return true;
  }
  if (name == "ball.angle") {
    robot.ball.angle = value.as_double();
    return true;
  }
  if (name == "ball.lastseen") {
    robot.ball.lastseen = value.as_double();
    return true;
  }
  if (name == "goal.distance") {
    robot.goal.distance = value.as_double();
    return true;
  }
  if (name == "goal.angle") {
    robot.goal.angle = value.as_double();
    return true;
  }
  if (name == "pose.x") {
    robot.pose.x = value.as_double();
    return true;
  }
  if (name == "pose.y") {
    robot.pose.y = value.as_double();
    return true;
  }
  if (name == "pose.theta") {
    robot.pose.theta = value.as_double();
    return true;
  }
  return false;
}

// The robot's field values as the members of a record's "inputs" (SPEC section 9).
inline void write_fields([[maybe_unused]] std::string& out, [[maybe_unused]] const Robot& robot) {
  [[maybe_unused]] const char* separator = "";
  ::fsc::append_field(out, separator, "ballknown", robot.ballknown);
  ::fsc::append_field(out, separator, "fallen", robot.fallen);
  ::fsc::append_field(out, separator, "ball.distance", robot.ball.distance);
  ::fsc::append_field(out, separator, "ball.angle", robot.ball.angle);
  ::fsc::append_field(out, separator, "ball.lastseen", robot.ball.lastseen);
  ::fsc::append_field(out, separator, "goal.distance", robot.goal.distance);
  ::fsc::append_field(out, separator, "goal.angle", robot.goal.angle);
  ::fsc::append_field(out, separator, "pose.x", robot.pose.x);
  ::fsc::append_field(out, separator, "pose.y", robot.pose.y);
  ::fsc::append_field(out, separator, "pose.theta", robot.pose.theta);
}

}  // namespace striker_fsc
