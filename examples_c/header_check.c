/* Compiled by CTest with -Wall -Wextra -pedantic -Werror in several C standards: the
 * header must be warning-free on its own, and usable twice (include guard). */
#include "psmodel.h"
#include "psmodel.h"

int psm_header_check(void);

int psm_header_check(void) {
    PsmFlightState s = psm_flight_state_steady(65000.0, 0.78, 350.0);
    PsmBatchInput in = {0};
    PsmStatus status = PSM_OK;
    uint32_t flags = PSM_MODEL_FLAG_FLIGHT_IDLE | PSM_LIMIT_FLAG_ATC_250_KT;
    (void)in;
    return (int)(status + flags) + (s.speed_kind == PSM_SPEED_KIND_MACH) +
           (PSM_VERSION_NUMBER > 0);
}
