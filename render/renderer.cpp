// Placeholder until issue 4 lands.
#include "renderer.hpp"
