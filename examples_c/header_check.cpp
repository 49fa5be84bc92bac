// Compiled by CTest with -Wall -Wextra -pedantic -Werror as C++: the header's extern "C"
// block and enums must be valid, warning-free C++.
#include "psmodel.h"
#include "psmodel.h"

int psm_header_check_cpp();

int psm_header_check_cpp() {
    PsmFlightState s = psm_flight_state_steady(65000.0, 0.78, 350.0);
    PsmBatchInput in{};
    PsmStatus status = PSM_OK;
    uint32_t flags = PSM_MODEL_FLAG_FLIGHT_IDLE | PSM_LIMIT_FLAG_ATC_250_KT;
    static_assert(sizeof(PsmStatus) == 4, "PsmStatus is 32 bits");
    (void)in;
    return static_cast<int>(status + flags) + (s.speed_kind == PSM_SPEED_KIND_MACH);
}
