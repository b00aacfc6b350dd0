// state_time and option_time count milliseconds; in a design, state.time counts seconds.
#include "Behavior.h"

option((Behavior) TimedWave)
{
  initial_state(raise)
  {
    transition
    {
      if(state_time > 1500)
        goto wave;
    }
  }

  state(wave)
  {
    transition
    {
      if(state_time >= 2 * 1000 && theHand.up)
        goto lower;
      else if(option_time > 10000)
        goto lower;
    }
  }

  state(lower)
  {
    transition
    {
      if(state_time)
        goto raise;
    }
  }
}
