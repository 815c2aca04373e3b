# vigil_security: the PKI and the DDS Security documents of a secure set (keys, certificates,
# signed governance and permissions, the security directory and its start-up check). OpenSSL's
# libcrypto only: no DDS headers, so the launcher, the tools and the tests can use it without Fast DDS.
file(GLOB VIGIL_SECURITY_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
add_library(vigil_security STATIC ${VIGIL_SECURITY_SOURCES})
find_package(OpenSSL REQUIRED)
target_include_directories(vigil_security PUBLIC "${VIGIL_SOURCE_ROOT}")
target_link_libraries(vigil_security PRIVATE OpenSSL::Crypto)
vigil_warnings(vigil_security)
