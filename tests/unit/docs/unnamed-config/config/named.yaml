# named
