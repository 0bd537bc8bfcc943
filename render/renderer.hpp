// Placeholder until issue 4 lands.
#pragma once
