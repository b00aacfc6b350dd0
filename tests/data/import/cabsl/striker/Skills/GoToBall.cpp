#include "Striker.h"

option((StrikerBehavior) GoToBall,
       args((float) speed,
            (float) stopDistance))
{
  initial_state(walking)
  {
    transition
    {
      if(theBallModel.distance < stopDistance)
        goto behindBall;
    }
    action
    {
      WalkToBall({.speed = speed});
    }
  }

  target_state(behindBall)
  {
    transition
    {
      if(theBallModel.distance > stopDistance + 100.f)
        goto walking;
    }
    action
    {
      Stand({.high = false});
    }
  }
}
