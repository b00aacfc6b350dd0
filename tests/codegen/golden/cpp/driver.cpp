// generated from striker.fsc by fsc — do not edit
// Reads INPUTS.jsonl (one object of robot field values per step) and prints the trace of
// SPEC section 7: ./striker [--inputs INPUTS.jsonl] [--steps N] [--explain]
// [--record-inputs] [--flush] [--link PORT [--link-host HOST] [--link-wait N]] (the live link,
// SPEC section 9: built in unless `make FSC_LINK=0`)
#include "controller.hpp"

int main(int argc, char** argv) {
  return ::fsc::jsonl_main<::striker_fsc::Striker, ::striker_fsc::Robot,
                          ::striker_fsc::set_field, ::striker_fsc::write_fields>(argc,
                                                                                        argv);
}
