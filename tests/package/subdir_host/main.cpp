#include "lpv/lpv_module.hpp"
int main() {
    return lpv::device_requirements().features.empty() ? 1 : 0;
}
