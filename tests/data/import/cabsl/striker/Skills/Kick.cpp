#include "Striker.h"

option((StrikerBehavior) Kick,
       args((KickInfo::KickType) kickType,
            (bool) mirrored))
{
  initial_state(aligning)
  {
    transition
    {
      if(std::abs(theBallModel.angle) < 10_deg && theBallModel.distance < 250.f)
        goto kicking;
      else if(state_time > 4000)
        goto failed;
    }
    action
    {
      AlignToBall({.mirrored = mirrored});
    }
  }

  state(kicking)
  {
    transition
    {
      if(theMotionInfo.kickDone)
        goto done;
      else if(state_time > 3000)
        goto failed;
    }
    action
    {
      KickBall({.kickType = kickType, .mirrored = mirrored});
    }
  }

  target_state(done) {}

  aborted_state(failed) {}
}
