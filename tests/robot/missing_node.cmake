# Stands in for the roslibjs conformance test on a machine without node/npm:
# fails, saying what to do, rather than skipping silently.
message(FATAL_ERROR "roslib conformance: node and npm were not found when the build was configured; "
                    "run scripts/setup.sh (Debian packages nodejs and npm) and configure again")
