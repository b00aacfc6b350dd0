/**
 * The striker: find the ball, walk to it, kick it; search again when it is lost.
 */
#include "Striker.h"

option((StrikerBehavior) PlayStriker,
       defs((float)(3000.f) ballLostTime))
{
  common_transition
  {
    if(!theGameState.isPlaying())
      goto waiting;
  }

  initial_state(waiting)
  {
    transition
    {
      if(theGameState.isPlaying())
        goto searchForBall;
    }
    action
    {
      LookForward();
      Stand({.high = true});
    }
  }

  state(searchForBall)
  {
    transition
    {
      if(theBallModel.seen)
        goto goToBall;
    }
    action
    {
      SearchBall();
      Stand();
    }
  }

  state(goToBall)
  {
    transition
    {
      if(theBallModel.timeSinceSeen > ballLostTime)
        goto searchForBall;
      else if(action_done)
        goto kick;
    }
    action
    {
      LookAtBall();
      GoToBall({.speed = 0.8f});
    }
  }

  state(kick)
  {
    transition
    {
      if(action_done || action_aborted)
        goto goToBall;
    }
    action
    {
      LookAtBall();
      Kick({.kickType = KickInfo::forwardLong});
    }
  }
}
