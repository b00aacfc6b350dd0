#include "Striker.h"

option((StrikerBehavior) Stand,
       args((bool) high))
{
  theMotionRequest.motion = MotionRequest::stand;
  theMotionRequest.standHigh = high;
}
