// Option parameters: args (given by the caller), defs (constants with defaults), load
// (constants from a configuration file) and vars (option-local variables).
#include "Behavior.h"

option((Behavior) ApproachTarget,
       args((float) distance,
            (bool) slowly,
            (const Pose2f&) target),
       defs((float)(300.f) nearDistance, /**< Close enough to stop. */
            (int)(2000) patience),
       vars((int)(0) attempts))
{
  initial_state(walking)
  {
    transition
    {
      if(distance < nearDistance)
        goto arrived;
      else if(state_time > patience)
        goto tired;
      else if(attempts > 3)
        goto tired;
      else if(target.translation.norm() < 10.f)
        goto arrived;
    }
    action
    {
      WalkForward({.speed = slowly ? 0.3f : 1.f,
                   .distance = distance});
    }
  }

  target_state(arrived)
  {
    action
    {
      Stand({.high = !slowly});
    }
  }

  aborted_state(tired) {}
}
