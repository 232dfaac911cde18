// One include, compiled as one core layer sees the core (test core.layers): it builds for a
// header of the layer itself and fails for one of a layer it is not built on.
#include WADC_PROBE_HEADER
