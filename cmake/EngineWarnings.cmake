# engine_set_warnings(<target>): the project's warning set; errors when ENGINE_WERROR is on (CI).
function(engine_set_warnings target)
    target_compile_options(${target} PRIVATE
        -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wimplicit-fallthrough
        -Wmissing-declarations -Wundef
        # Vulkan structs are zero-initialised with `VkFoo info{VK_STRUCTURE_TYPE_FOO}`.
        -Wno-missing-field-initializers)
    if(ENGINE_WERROR)
        target_compile_options(${target} PRIVATE -Werror)
    endif()
endfunction()
