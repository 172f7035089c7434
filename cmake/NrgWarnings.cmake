# Warning flags for nrg's own targets (third-party headers are included as SYSTEM).
function(nrg_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual)
  if(NRG_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(NRG_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 with -fsanitize reports false "may be used uninitialized" inside libstdc++'s
    # <regex> and <functional>; the Release tree keeps the warning.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()
