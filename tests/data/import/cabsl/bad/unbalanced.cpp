option((Behavior) Broken)
{
  initial_state(start)
  {
    transition
    {
      if(theBall.seen)
        goto start;
  }
