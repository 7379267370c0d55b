# The layering rules of docs/design.md §4, checked on the #include lines of every C++ source and header:
#   cmake -P tools/check_layering.cmake                 this repository
#   cmake -DROOT=dir -P tools/check_layering.cmake      another tree (the tests' fixture)
# Prints one line per broken rule, "file:line: #include X breaks RULE: why", and fails when
# there is any. Rules:
#   core-pure               core/ includes only core/, Eigen and the C++ standard library: no
#                           logging (spdlog), no JSON (nlohmann), no middleware, no I/O headers.
#   dds-at-the-edge         Fast DDS (fastdds/, fastrtps/, fastcdr/) only in idl/ and the three
#                           processes (agent/, channel/, orchestrator/); of the tests and
#                           benchmarks, only those of the wire (tests/idl/, tests/system/, bench/,
#                           and the wire-sample fuzz target in fuzz/).
#                           runtime/, deploy/, cli/, config/, output/, sim/, analysis/ and any
#                           new folder reach DDS only through idl/'s own API.
#   generated-stays-in-idl  fastddsgen's headers (named after idl/**/*.idl) only in idl/ and fuzz/
#                           (whose wire target feeds malformed samples of the generated types to
#                           idl/convert.h): not in the processes, the tests or the benchmarks.
#                           (fastddsgen writes C++: a C source's header of that name is another
#                           IDL compiler's, e.g. Cyclone DDS's idlc for tests/system/ros2_peer.c.)
#   spelled-includes        every #include names its header as <x> or "x": an #include of a
#                           macro would hide what it includes from these rules.
# Includes are followed through the tree's own headers: including an idl/ header that includes
# Fast DDS is including Fast DDS. A declaration in Fast DDS's namespace (namespace eprosima)
# outside the folders that may include it breaks dds-at-the-edge as an include would. Includes
# inside block comments and #if 0 are not told apart. C and C++ sources and headers are read.
cmake_minimum_required(VERSION 3.22)

if(NOT DEFINED ROOT)
  get_filename_component(ROOT "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
endif()
get_filename_component(ROOT "${ROOT}" ABSOLUTE)
# A deliberately broken tree the tests run this checker on; not part of this one.
if(NOT DEFINED EXCLUDE)
  set(EXCLUDE tests/layering/fixture)
endif()

set(dds_allowed idl agent channel orchestrator tests/idl tests/system bench fuzz)
set(generated_allowed idl fuzz)
set(dds_why "only idl/, the processes (agent/ channel/ orchestrator/) and the wire's tests and \
benchmarks (tests/idl/ tests/system/ bench/ fuzz/) include Fast DDS, everything else uses idl/'s API")
set(generated_why "fastddsgen's headers stay inside idl/ and its fuzz target (idl/ exposes messages.h and \
participant.h instead)")
set(core_why "core/ includes only core/, Eigen and the C++ standard library")

# The C++17 standard library headers core/ may use (I/O ones excepted: core does no I/O).
set(core_std_headers
  algorithm any array atomic bitset cassert cctype cerrno cfenv cfloat charconv chrono cinttypes
  climits clocale cmath complex condition_variable csetjmp csignal cstdarg cstddef cstdint
  cstdlib cstring ctime cuchar cwchar cwctype deque exception execution forward_list functional
  future initializer_list iomanip ios iosfwd istream iterator limits list locale map memory
  memory_resource mutex new numeric optional ostream queue random ratio regex scoped_allocator set
  shared_mutex sstream stack stdexcept streambuf string string_view system_error thread tuple
  type_traits typeindex typeinfo unordered_map unordered_set utility valarray variant vector)
set(core_io_headers cstdio fstream filesystem iostream)

if(NOT IS_DIRECTORY "${ROOT}/core" OR NOT IS_DIRECTORY "${ROOT}/idl")
  message(FATAL_ERROR "check_layering: ROOT = ${ROOT}, expected a tree with core/ and idl/")
endif()

# fastddsgen names its headers after the IDL file (2.x: X.h, XPubSubTypes.h, XTypeObject.h;
# 3.x: .hpp, XCdrAux.hpp, XTypeObjectSupport.hpp).
file(GLOB_RECURSE idl_files RELATIVE "${ROOT}/idl" "${ROOT}/idl/*.idl")  # idl/ros2/ too
set(generated_names)
foreach(idl IN LISTS idl_files)
  get_filename_component(base "${idl}" NAME_WE)
  foreach(suffix "" PubSubTypes TypeObject CdrAux TypeObjectSupport)
    list(APPEND generated_names ${base}${suffix}.h ${base}${suffix}.hpp ${base}${suffix}.ipp)
  endforeach()
endforeach()

# The sources: every C or C++ file under ROOT but hidden folders, build trees (build/, build-*/,
# build_*/ and out/, or any folder with a CMakeCache.txt) and EXCLUDE.
file(GLOB top_entries RELATIVE "${ROOT}" "${ROOT}/*")
set(sources)
foreach(entry IN LISTS top_entries)
  set(path "${ROOT}/${entry}")
  if(entry MATCHES "^(\\.|build$|build[-_]|out$)" OR EXISTS "${path}/CMakeCache.txt")
    continue()
  endif()
  if(IS_DIRECTORY "${path}")
    file(GLOB_RECURSE found RELATIVE "${ROOT}" "${path}/*")
  else()
    set(found "${entry}")
  endif()
  foreach(file IN LISTS found)
    if(NOT file MATCHES "\\.(h|hh|hpp|hxx|ipp|inl|c|cc|cpp|cxx)$")
      continue()
    endif()
    set(excluded FALSE)
    foreach(prefix IN LISTS EXCLUDE)
      string(FIND "${file}" "${prefix}/" at)
      if(at EQUAL 0)
        set(excluded TRUE)
      endif()
    endforeach()
    if(NOT excluded)
      list(APPEND sources "${file}")
    endif()
  endforeach()
endforeach()
list(SORT sources)
if(NOT sources)
  message(FATAL_ERROR "check_layering: no C++ sources under ${ROOT}")
endif()

# The folder whose rules apply: the top folder, or tests/<folder>.
function(area_of file out)
  string(REGEX MATCH "^tests/[^/]+/|^[^/]+/" area "${file}")
  string(REGEX REPLACE "/$" "" area "${area}")
  set(${out} "${area}" PARENT_SCOPE)
endfunction()

# An include's file in the tree ("" if none): next to the includer first, then from ROOT.
function(resolve includer target out)
  get_filename_component(dir "${includer}" DIRECTORY)
  set(found "")
  foreach(base "${ROOT}/${dir}" "${ROOT}")
    get_filename_component(candidate "${base}/${target}" ABSOLUTE)
    if(EXISTS "${candidate}" AND NOT IS_DIRECTORY "${candidate}")
      file(RELATIVE_PATH rel "${ROOT}" "${candidate}")
      if(NOT rel MATCHES "^\\.\\./")
        set(found "${rel}")
        break()
      endif()
    endif()
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

# Reads every file's includes: global property INC:<file> = list of "line|<x>|resolved" or
# "line|\"x\"|resolved" entries. '|' separates; an include never holds one. UNSPELLED:<file>:
# the lines of includes of a macro; EPROSIMA:<file>: the lines that open namespace eprosima.
set(include_count 0)
foreach(file IN LISTS sources)
  file(READ "${ROOT}/${file}" text)
  # Make the text a CMake list of lines: neutralize ';', '[', ']' and '\' first.
  string(REGEX REPLACE "[][;\\\\\r]" " " text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(entries)
  set(unspelled)
  set(eprosima)
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    if(line MATCHES "^[ \t]*namespace[ \t]+eprosima([^A-Za-z0-9_]|$)")
      list(APPEND eprosima "${n}")
    endif()
    if(line MATCHES "^[ \t]*#[ \t]*include[ \t]*([^<\" \t].*)$")
      string(STRIP "${CMAKE_MATCH_1}" macro)
      list(APPEND unspelled "${n}|${macro}")
      math(EXPR include_count "${include_count} + 1")
    elseif(line MATCHES "^[ \t]*#[ \t]*include[ \t]*([<\"])([^>\"]+)[>\"]")
      set(target "${CMAKE_MATCH_2}")
      if(CMAKE_MATCH_1 STREQUAL "<")
        set(spelled "<${target}>")
      else()
        set(spelled "\"${target}\"")
      endif()
      resolve("${file}" "${target}" resolved)
      list(APPEND entries "${n}|${spelled}|${resolved}")
      math(EXPR include_count "${include_count} + 1")
    endif()
  endforeach()
  set_property(GLOBAL PROPERTY "INC:${file}" "${entries}")
  set_property(GLOBAL PROPERTY "UNSPELLED:${file}" "${unspelled}")
  set_property(GLOBAL PROPERTY "EPROSIMA:${file}" "${eprosima}")
endforeach()

# What one include is by itself: "fastdds", "generated" or "".
function(kind_of spelled resolved out)
  set(kind "")
  string(REGEX REPLACE "^[<\"](.*)[>\"]$" "\\1" target "${spelled}")
  get_filename_component(name "${target}" NAME)
  if(target MATCHES "^(fastdds|fastrtps|fastcdr)/")
    set(kind fastdds)
  elseif(resolved STREQUAL "" AND name IN_LIST generated_names)
    set(kind generated)
  endif()
  set(${out} "${kind}" PARENT_SCOPE)
endfunction()

# An entry of INC:<file> into line, spelled and resolved.
macro(split_entry entry)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 line)
  list(GET parts 1 spelled)
  list(LENGTH parts count)
  set(resolved "")
  if(count GREATER 2)
    list(GET parts 2 resolved)
  endif()
endmacro()

# Which files reach an include of each kind through the tree's own headers, and by which chain:
# global property REACH:<kind>:<file> = "" or e.g. "runtime/inbox.h:4: #include \"idl/convert.h\"
# -> idl/convert.h:4: #include \"otaform.h\"". Grown to a fixpoint (include cycles are fine).
foreach(kind fastdds generated)
  set(pending)
  foreach(file IN LISTS sources)
    set_property(GLOBAL PROPERTY "REACH:${kind}:${file}" "")
    get_property(entries GLOBAL PROPERTY "INC:${file}")
    foreach(entry IN LISTS entries)
      split_entry("${entry}")
      kind_of("${spelled}" "${resolved}" direct)
      if(direct STREQUAL kind)
        set_property(GLOBAL PROPERTY "REACH:${kind}:${file}" "${file}:${line}: #include ${spelled}")
        break()
      endif()
    endforeach()
    get_property(where GLOBAL PROPERTY "REACH:${kind}:${file}")
    if(where STREQUAL "")
      list(APPEND pending "${file}")
    endif()
  endforeach()
  set(changed TRUE)
  while(changed)
    set(changed FALSE)
    foreach(file IN LISTS pending)
      get_property(entries GLOBAL PROPERTY "INC:${file}")
      foreach(entry IN LISTS entries)
        split_entry("${entry}")
        if(resolved STREQUAL "")
          continue()
        endif()
        get_property(sub GLOBAL PROPERTY "REACH:${kind}:${resolved}")
        if(NOT sub STREQUAL "")
          set_property(GLOBAL PROPERTY "REACH:${kind}:${file}"
                       "${file}:${line}: #include ${spelled} -> ${sub}")
          list(REMOVE_ITEM pending "${file}")
          set(changed TRUE)
          break()
        endif()
      endforeach()
    endforeach()
  endwhile()
endforeach()

# Why a core/ include breaks core-pure ("" when it does not).
function(core_breach spelled resolved out)
  string(REGEX REPLACE "^[<\"](.*)[>\"]$" "\\1" target "${spelled}")
  set(why "")
  if(NOT resolved STREQUAL "")
    if(NOT resolved MATCHES "^core/")
      set(why "${core_why}: ${resolved} is outside core/")
    endif()
  elseif(spelled MATCHES "^<" AND target IN_LIST core_std_headers)
  elseif(spelled MATCHES "^<" AND target MATCHES "^(unsupported/)?Eigen/")
  elseif(spelled MATCHES "^<" AND target IN_LIST core_io_headers)
    set(why "${core_why}, and does no I/O")
  elseif(target MATCHES "^spdlog/")
    set(why "${core_why}: no logging")
  elseif(target MATCHES "^nlohmann/")
    set(why "${core_why}: no JSON")
  elseif(target MATCHES "^(fastdds|fastrtps|fastcdr)/")
    set(why "${core_why}: no middleware")
  else()
    set(why "${core_why}: ${spelled} is none of them")
  endif()
  set(${out} "${why}" PARENT_SCOPE)
endfunction()

set(violations 0)
set(violating_files)
macro(report file line spelled rule through why)
  if("${through}" STREQUAL "")
    message(NOTICE "${file}:${line}: #include ${spelled} breaks ${rule}: ${why}")
  else()
    message(NOTICE "${file}:${line}: #include ${spelled} breaks ${rule} (through ${through}): ${why}")
  endif()
  math(EXPR violations "${violations} + 1")
  list(APPEND violating_files "${file}")
endmacro()

foreach(file IN LISTS sources)
  area_of("${file}" area)
  get_property(unspelled GLOBAL PROPERTY "UNSPELLED:${file}")
  foreach(entry IN LISTS unspelled)
    string(REPLACE "|" ";" parts "${entry}")
    list(GET parts 0 line)
    list(GET parts 1 macro)
    report("${file}" "${line}" "${macro}" spelled-includes ""
           "an #include of a macro hides its header from these rules; name it as <x> or \"x\"")
  endforeach()
  if(NOT area IN_LIST dds_allowed)
    get_property(eprosima GLOBAL PROPERTY "EPROSIMA:${file}")
    foreach(line IN LISTS eprosima)
      message(NOTICE "${file}:${line}: namespace eprosima breaks dds-at-the-edge: ${dds_why}")
      math(EXPR violations "${violations} + 1")
      list(APPEND violating_files "${file}")
    endforeach()
  endif()
  get_property(entries GLOBAL PROPERTY "INC:${file}")
  foreach(entry IN LISTS entries)
    split_entry("${entry}")
    if(area STREQUAL "core")
      core_breach("${spelled}" "${resolved}" why)
      if(NOT why STREQUAL "")
        report("${file}" "${line}" "${spelled}" core-pure "" "${why}")
      endif()
    endif()
    kind_of("${spelled}" "${resolved}" direct)
    foreach(kind fastdds generated)
      if(kind STREQUAL "fastdds")
        set(rule dds-at-the-edge)
        set(allowed ${dds_allowed})
        set(why "${dds_why}")
      else()
        set(rule generated-stays-in-idl)
        set(allowed ${generated_allowed})
        set(why "${generated_why}")
      endif()
      if(area IN_LIST allowed)
        continue()
      endif()
      # fastddsgen writes C++: a C source's header of such a name is another IDL compiler's
      # (tests/system/ros2_peer.c: Cyclone DDS's idlc over idl/ros2/ros2_types.idl).
      if(kind STREQUAL "generated" AND file MATCHES "\\.c$")
        continue()
      endif()
      if(direct STREQUAL kind)
        report("${file}" "${line}" "${spelled}" ${rule} "" "${why}")
      elseif(NOT resolved STREQUAL "")
        get_property(through GLOBAL PROPERTY "REACH:${kind}:${resolved}")
        string(FIND "${through}" "-> ${file}:" back)  # round a cycle to its own include
        if(NOT through STREQUAL "" AND back EQUAL -1)
          report("${file}" "${line}" "${spelled}" ${rule} "${through}" "${why}")
        endif()
      endif()
    endforeach()
  endforeach()
endforeach()

list(LENGTH sources file_count)
if(violations GREATER 0)
  list(REMOVE_DUPLICATES violating_files)
  list(LENGTH violating_files bad_files)
  message(FATAL_ERROR "check_layering: ${violations} broken layering rule(s) in ${bad_files} of \
${file_count} files under ${ROOT} (rules: tools/check_layering.cmake)")
endif()
message(STATUS "check_layering: ${file_count} files, ${include_count} includes under ${ROOT}: \
the layering holds")
