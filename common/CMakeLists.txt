# The shared core: every .cpp below common/ (scene/ included) goes into ris_common.
file(GLOB_RECURSE RIS_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ris_common STATIC ${RIS_COMMON_SOURCES})
target_include_directories(ris_common PUBLIC ${STB_INCLUDE_DIR})
target_link_libraries(ris_common PUBLIC glm::glm Threads::Threads PRIVATE tinyexr::tinyexr)
target_compile_definitions(ris_common PUBLIC GLM_ENABLE_EXPERIMENTAL)
if(RIS_LTO_ON)
  target_compile_options(ris_common PRIVATE -flto=auto -ffat-lto-objects)
endif()
