# generated from striker.fsc by fsc — do not edit
"""Run controller Striker on INPUTS.jsonl and print the trace (SPEC section 7).

    python main.py [--inputs INPUTS.jsonl] [--steps N] [--explain]
"""

import sys

import actions
import fsc_runtime
from striker_controller import Striker

if __name__ == "__main__":
    sys.exit(fsc_runtime.main(Striker, actions))
