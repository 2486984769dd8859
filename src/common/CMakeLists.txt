seamtrack_stage(common SOURCES error.cpp DEPS Threads::Threads)
