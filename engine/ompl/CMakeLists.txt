# The OMPL bridge (room `ompl`, taws::ompl): an ompl::base::SpaceInformation as
# collision back end of the roadmap builders, and roadmaps as
# ompl::base::PlannerData. A library of its own, outside taws::engine, so that
# the engine compiles without OMPL's and Boost's headers.
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)

# OMPL's config lists /usr/include among its include directories; a system
# folder as an include directory of our own would break #include_next.
set(_ompl_includes ${OMPL_INCLUDE_DIRS})
list(REMOVE_ITEM _ompl_includes /usr/include /usr/local/include)
list(REMOVE_DUPLICATES _ompl_includes)

taws_add_room(ompl
  SOURCES OmplChecker.cpp PlannerDataExport.cpp
  USES core collision roadmap
  PUBLIC ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem Boost::system)
target_include_directories(taws_ompl SYSTEM PUBLIC ${_ompl_includes})
install(TARGETS taws_ompl EXPORT tawsOmplTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

