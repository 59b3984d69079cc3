# The benchmark's probes of the device's limits.
engine_add_shader(bench/copy.comp)
engine_add_shader(bench/alu.comp)
