# Package test: install this build into a scratch prefix, then configure, build and run a tiny
# consumer project (consumer/) that does find_package(swc) and links swc::swc against it.
# It proves the install rule, the exported targets and swcConfig.cmake's dependency list.
add_test(NAME package.find_package_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DSWC_BUILD_DIR=${CMAKE_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=$<IF:$<BOOL:$<CONFIG>>,$<CONFIG>,Release>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
# It writes only under its own binary folder, so it may run beside other tests. Budget 60 s;
# time out at twice that.
set_tests_properties(package.find_package_consumer PROPERTIES TIMEOUT 120 LABELS package)
