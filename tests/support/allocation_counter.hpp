// Counts heap allocations (global operator new is replaced in allocation_counter.cpp for the
// whole test program), so a test can assert that a control sample makes none.
#pragma once

namespace biped::test {
long heapAllocations();  // operator new calls so far
}
