# Warning flags for nrg's own targets (third-party headers are included as SYSTEM).
function(nrg_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual)
  if(NRG_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
