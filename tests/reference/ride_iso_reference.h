/* tests/reference/ride_iso_reference.h - written by ride_iso_reference.py: RMS
 * values of the full car on the isotropic surface, class C, 20 m/s. */
#define RIDE_ISO_REF_HEAVE_ACC_WK 0.4080787113832518
#define RIDE_ISO_REF_TRAVEL_RL 0.012505549823231057
#define RIDE_ISO_REF_TIRE_LOAD_RL 711.23393131368857
