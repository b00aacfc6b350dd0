/**
 * States of every kind: initial, ordinary, target and aborted, and plain gotos.
 */
#include "Behavior.h"

option((Behavior) WaitForSignal)
{
  initial_state(waiting)
  {
    transition
    {
      if(theSignal.received)
        goto acting;
    }
    action
    {
      Stand();
    }
  }

  state(acting)
  {
    transition
    {
      if(theSignal.cancelled)
        goto failed;
      if(theSignal.completed)
        goto finished;
    }
    action
    {
      Wave();
    }
  }

  target_state(finished)
  {
    action
    {
      Stand();
    }
  }

  aborted_state(failed) {}
}
