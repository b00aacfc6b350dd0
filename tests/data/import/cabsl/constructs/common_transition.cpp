// A common transition comes before every state's own; a goto to the current state there
// stops the decision (the state's own transition is not run); locals declared in it are
// read by the conditions after them.
#include "Behavior.h"

option((Behavior) FollowGame)
{
  common_transition
  {
    const bool penalized = theGameState.penalty != 0;
    if(penalized)
      goto standing;
    else if(theGameState.isFinished())
      goto finished;
  }

  initial_state(standing)
  {
    transition
    {
      if(!penalized && theGameState.isPlaying())
        goto playing;
    }
  }

  state(playing)
  {
    transition
    {
      if(theGameState.isSet())
        goto standing;
    }
  }

  state(finished) {}
}
