// The one piece of the C++ runtime the firmware image provides itself: a call through a vtable
// slot of an abstract class (a bug) is reported and stops, instead of linking libsupc++'s
// terminate machinery.
#include "board.h"

extern "C" void __cxa_pure_virtual() {
    slv_board_puts("\n*** FAULT: pure virtual function called\n");
    slv_board_exit(134);
}
