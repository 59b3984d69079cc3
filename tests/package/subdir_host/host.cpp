int host_function() {
    return 0;
}
