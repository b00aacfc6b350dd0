// What the condition language cannot say stays raw code: method calls with arguments,
// array indexes, locals computed by C++ code, lambdas, side effects in a transition,
// statements no goto follows and code before the states.
#include "Behavior.h"

option((Behavior) TrackObstacle,
       vars((Angle)(0_deg) startAngle))
{
  const Pose2f relative = theRobotPose.inverse() * theObstacle.pose;
  auto near = [&](float d) { return relative.translation.norm() < d; };
  theBehaviorStatus.activity = BehaviorStatus::tracking;

  initial_state(watching)
  {
    transition
    {
      if(theFrameInfo.getTimeSince(theObstacle.lastSeen) > 500)
        goto lost;
      else if(near(400.f))
      {
        startAngle = theOdometry.rotation;
        goto avoiding;
      }
      else if(theObstacles.list[0].distance < 200.f)
        goto avoiding;
      FAIL("unexpected");
    }
  }

  state(avoiding)
  {
    transition
    {
      if(std::abs(theOdometry.rotation - startAngle) > 90_deg)
        goto watching;
      if(relative.translation.x() > 0.f)
        goto watching;
    }
    action
    {
      Turn({.angle = startAngle + 90_deg});
    }
  }

  state(lost) {}
}
