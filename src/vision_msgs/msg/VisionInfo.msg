# Provides meta-information about a visual pipeline.
#
# detectnet publishes one (latched) on its vision_info topic and puts the class
# labels on the parameter server at database_location (e.g. /detectnet/class_labels).

Header header

# Name of the vision pipeline: the model that produced the results.
string method

# Location of the class-name database: a parameter-server key holding a list of
# label strings, indexed by class id.
string database_location

# Revision of the database; changes whenever the labels change.
int32 database_version
