/**
 * A goalkeeper in one file: options defined inline (no class prefix), like CABSL's example.
 */
option(Keeper,
       defs((float)(1500.f) dangerDistance,
            (float)(800.f) diveDistance))
{
  common_transition
  {
    if(theGameState.state == GameState::penalized)
      goto guardGoal;
  }

  initial_state(guardGoal)
  {
    transition
    {
      if(theGameState.state == GameState::playing && theBall.seen &&
         theBall.distance < dangerDistance)
        goto block;
    }
    action
    {
      Position({.x = -4300.f, .y = theBall.y * 0.3f});
    }
  }

  state(block)
  {
    transition
    {
      if(!theBall.seen || theBall.distance > dangerDistance + 200.f)
        goto guardGoal;
      else if(theBall.speed < -500.f && theBall.distance < diveDistance)
        goto dive;
    }
    action
    {
      Position({.x = -4300.f, .y = theBall.y});
    }
  }

  state(dive)
  {
    transition
    {
      if(action_done && state_time > 1000)
        goto getUp;
    }
    action
    {
      Dive({.left = theBall.y > 0.f});
    }
  }

  state(getUp)
  {
    transition
    {
      if(action_done)
        goto guardGoal;
    }
    action
    {
      GetUp();
    }
  }
}

option(Dive, args((bool) left))
{
  initial_state(falling)
  {
    transition
    {
      if(state_time > 800)
        goto lying;
    }
    action
    {
      SpecialAction({.id = SpecialAction::dive, .mirror = left});
    }
  }

  target_state(lying) {}
}

option(GetUp)
{
  initial_state(rising)
  {
    transition
    {
      if(theFallState.upright)
        goto up;
    }
    action
    {
      SpecialAction({.id = SpecialAction::getUp});
    }
  }

  target_state(up) {}
}
