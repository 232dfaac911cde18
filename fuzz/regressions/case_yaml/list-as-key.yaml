# A list as a key (found by case_yaml): once an exception of yaml-cpp, now an InputError.
? [1, 2]
: 3
name: x
