// Action blocks: calls with named arguments, without, assignments to an output, locals
// read by arguments, a conditional call, a loop and select_option.
#include "Behavior.h"

option((Behavior) Gesture)
{
  initial_state(pointing)
  {
    action
    {
      const float reach = theArm.length * 0.9f;
      PointAt({.x = reach, .y = 0.f, .fast = true});
      theMotionRequest.speed = 0.5f;
      theMotionRequest.motion = MotionRequest::stand;
      LookForward();
      if(theBall.seen)
        LookAtBall();
      for(int i = 0; i < 2; ++i)
        Blink();
      Say({.text = "hello"});
      Nod(2, 0.5f);
    }
  }

  state(choosing)
  {
    action
    {
      select_option({"Wave", "Bow"});
    }
  }
}
