# The OMPL bridge: an ompl::base::SpaceInformation as collision back end of the
# roadmap builders, and roadmaps as ompl::base::PlannerData. A library of its
# own so that the engine compiles without OMPL's and Boost's headers.
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)

add_library(taws_ompl STATIC
  OmplChecker.cpp
  PlannerDataExport.cpp
)
add_library(taws::ompl ALIAS taws_ompl)
target_include_directories(taws_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
target_link_libraries(taws_ompl
  PUBLIC taws::engine ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem Boost::system
  PRIVATE taws_warnings)
