# reachcast_python_with(MODULE OUT): OUT is the first python3 on the PATH that imports MODULE, or
# empty. A pyenv or venv python3 in front of Debian's may lack Debian's numpy and matplotlib.
function(reachcast_python_with module out)
  set(${out} "" PARENT_SCOPE)
  string(REPLACE ":" ";" path_dirs "$ENV{PATH}")
  foreach(dir IN LISTS path_dirs)
    if(EXISTS "${dir}/python3")
      execute_process(COMMAND "${dir}/python3" -c "import ${module}"
        RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
      if(status EQUAL 0)
        set(${out} "${dir}/python3" PARENT_SCOPE)
        return()
      endif()
    endif()
  endforeach()
endfunction()
