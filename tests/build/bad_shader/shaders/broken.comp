#version 460
// Line 7 uses an undeclared identifier: the build must fail naming this file and line.
layout(local_size_x = 1) in;
layout(binding = 0, std430) buffer Out { float v[]; };

void main() {
    v[0] = undeclared_value;
}
