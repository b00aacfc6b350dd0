// Scoped enum values become int constants of the profile; fields compared with them ints.
#include "Behavior.h"

option((Behavior) FollowRole,
       args((PositionRole::Type)(PositionRole::defender) fallback))
{
  initial_state(defending)
  {
    transition
    {
      if(theStrategy.role == PositionRole::striker)
        goto attacking;
      else if(theStrategy.role != fallback)
        goto other;
    }
  }

  state(attacking)
  {
    transition
    {
      if(theStrategy.role == PositionRole::defender)
        goto defending;
    }
    action
    {
      Kick({.kickType = KickInfo::forwardFast, .power = 1.f});
    }
  }

  state(other)
  {
    transition
    {
      if(theStrategy.role == PositionRole::defender || theStrategy.role == fallback)
        goto defending;
    }
  }
}
