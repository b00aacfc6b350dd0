// Nested if/else trees, else-if chains, braces, consecutive ifs and a goto to the
// state itself (it stops the decision: CABSL stays without re-entering).
#include "Behavior.h"

option((Behavior) ChooseSide)
{
  initial_state(centre)
  {
    transition
    {
      if(theBall.seen)
      {
        if(theBall.y > 500.f)
          goto left;
        else if(theBall.y < -500.f)
          goto right;
        else
          goto centre;
      }
      else if(theBall.lostTime > 2000)
        goto searching;
      if(theTeam.forceLeft)
        goto left;
    }
  }

  state(left)
  {
    transition
    {
      if(!theBall.seen)
        goto searching;
      else if(theBall.y < 300.f && !theTeam.forceLeft)
        goto centre;
    }
  }

  state(right)
  {
    transition
    {
      if(!theBall.seen)
        goto searching;
      if(theBall.y > -300.f)
        goto centre;
    }
  }

  state(searching)
  {
    transition
    {
      if(theBall.seen && (theBall.y > 500.f || theTeam.forceLeft))
        goto left;
      else if(theBall.seen)
        goto centre;
    }
  }
}
