// Deliberate violation for the CheckNoHeapNoThrow self-test: heap, operator new/delete and a
// throw in a firmware-image link. Never run; only its symbols matter.
#include <cstdlib>

int main() {
    void* block = std::malloc(64);
    int* volatile value = new int(7);  // volatile: GCC may not elide the new/delete pair
    delete value;
    std::free(block);
    if (block == nullptr) throw 1;
    return 0;
}
